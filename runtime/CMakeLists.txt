# voxshell runtime: the part a haptic driver embeds. C++ standard library only; builds on its own
# (cmake -S runtime) or as part of the whole project, and installs as the CMake package voxshell::runtime.
cmake_minimum_required(VERSION 3.16)
include(${CMAKE_CURRENT_LIST_DIR}/version.cmake)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(voxshell_runtime VERSION ${VOXSHELL_VERSION} LANGUAGES CXX)
  include(GNUInstallDirs)
  set(VOXSHELL_RUNTIME_STANDALONE ON)
endif()

configure_file(include/voxshell/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/voxshell/version.h @ONLY)

add_library(voxshell_runtime
  src/status.cpp
  src/cpu.cpp
  src/xxhash64.cpp
  src/voxmap_reader.cpp
  src/voxmap_clearance.cpp
  src/pointshell_reader.cpp
  src/contact.cpp
  src/contact_kernel.cpp
  src/contact_scene.cpp
  src/contact_pool.cpp
  src/dynamics.cpp
  src/simulation.cpp
  src/haptic_loop.cpp
)
add_library(voxshell::runtime ALIAS voxshell_runtime)
find_package(Threads REQUIRED)
target_link_libraries(voxshell_runtime PUBLIC Threads::Threads)  # the haptic loop's thread
# Only the API (VS_API, voxshell/export.h) is visible outside the library; a shared build also exports
# nothing else (the version script hides the standard library's inline instances).
set_target_properties(voxshell_runtime PROPERTIES OUTPUT_NAME voxshell_runtime EXPORT_NAME runtime
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${VOXSHELL_VERSION} SOVERSION 0)
get_target_property(voxshell_runtime_type voxshell_runtime TYPE)
if(voxshell_runtime_type STREQUAL "SHARED_LIBRARY" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(voxshell_runtime PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols.map")
  set_property(TARGET voxshell_runtime APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols.map)
endif()
target_compile_features(voxshell_runtime PUBLIC cxx_std_17)
target_include_directories(voxshell_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(COMMAND voxshell_warnings)
  voxshell_warnings(voxshell_runtime)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS voxshell_runtime EXPORT voxshellRuntimeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/voxshell DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/voxshell/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/voxshell)
install(EXPORT voxshellRuntimeTargets NAMESPACE voxshell:: FILE voxshellTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voxshell)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(Threads)\ninclude(\${CMAKE_CURRENT_LIST_DIR}/voxshellTargets.cmake)\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/voxshellConfigVersion.cmake
  VERSION ${VOXSHELL_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voxshell)
