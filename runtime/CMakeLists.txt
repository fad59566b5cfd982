# voxshell runtime: the part a haptic driver embeds. C++ standard library only; builds on its own
# (cmake -S runtime) or as part of the whole project, and installs as the CMake package voxshell::runtime.
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(voxshell_runtime VERSION 0.1.0 LANGUAGES CXX)
  include(GNUInstallDirs)
  set(VOXSHELL_RUNTIME_STANDALONE ON)
endif()

add_library(voxshell_runtime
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
set_target_properties(voxshell_runtime PROPERTIES OUTPUT_NAME voxshell_runtime EXPORT_NAME runtime
  POSITION_INDEPENDENT_CODE ON)
target_compile_features(voxshell_runtime PUBLIC cxx_std_17)
target_include_directories(voxshell_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(COMMAND voxshell_warnings)
  voxshell_warnings(voxshell_runtime)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS voxshell_runtime EXPORT voxshellRuntimeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/voxshell DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT voxshellRuntimeTargets NAMESPACE voxshell:: FILE voxshellTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voxshell)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(Threads)\ninclude(\${CMAKE_CURRENT_LIST_DIR}/voxshellTargets.cmake)\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/voxshellConfigVersion.cmake
  VERSION 0.1.0 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/voxshellConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/voxshell)
