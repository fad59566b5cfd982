# The examples, two complete programs a driver can start from. Built against the installed runtime package
# (cmake -S examples -DCMAKE_PREFIX_PATH=<prefix>), or, inside the voxshell build, against its runtime.
cmake_minimum_required(VERSION 3.16)
project(voxshell_examples LANGUAGES C CXX)
if(NOT TARGET voxshell::runtime)
  find_package(voxshell CONFIG REQUIRED)
endif()
add_executable(contact_force_c contact_force.c)
target_link_libraries(contact_force_c PRIVATE voxshell::runtime)
set_target_properties(contact_force_c PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
add_executable(haptic_tick_cpp haptic_tick.cpp)
target_link_libraries(haptic_tick_cpp PRIVATE voxshell::runtime)
target_compile_features(haptic_tick_cpp PRIVATE cxx_std_17)
