# A driver's view of the runtime: find the installed package and link voxshell::runtime, nothing else.
cmake_minimum_required(VERSION 3.16)
project(voxshell_runtime_consumer LANGUAGES C CXX)
find_package(voxshell REQUIRED CONFIG)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE voxshell::runtime)
set_target_properties(consumer PROPERTIES LINKER_LANGUAGE CXX)
# The C++ layer compiles against the installed headers alone.
add_executable(consumer_cpp consumer.cpp)
target_link_libraries(consumer_cpp PRIVATE voxshell::runtime)
