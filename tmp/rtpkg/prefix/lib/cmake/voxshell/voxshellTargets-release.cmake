#----------------------------------------------------------------
# Generated CMake target import file for configuration "Release".
#----------------------------------------------------------------

# Commands may need to know the format version.
set(CMAKE_IMPORT_FILE_VERSION 1)

# Import target "voxshell::runtime" for configuration "Release"
set_property(TARGET voxshell::runtime APPEND PROPERTY IMPORTED_CONFIGURATIONS RELEASE)
set_target_properties(voxshell::runtime PROPERTIES
  IMPORTED_LINK_INTERFACE_LANGUAGES_RELEASE "CXX"
  IMPORTED_LOCATION_RELEASE "${_IMPORT_PREFIX}/lib/libvoxshell_runtime.a"
  )

list(APPEND _cmake_import_check_targets voxshell::runtime )
list(APPEND _cmake_import_check_files_for_voxshell::runtime "${_IMPORT_PREFIX}/lib/libvoxshell_runtime.a" )

# Commands beyond this point should not need to know the version.
set(CMAKE_IMPORT_FILE_VERSION)
