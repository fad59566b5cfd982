# The haptic loop and its lock-free exchanges under ThreadSanitizer, against the runtime alone (installed with
# -fsanitize=thread): cheap enough for every test run, unlike a TSan build of the whole project.
cmake_minimum_required(VERSION 3.16)
project(voxshell_runtime_tsan LANGUAGES CXX)
find_package(voxshell REQUIRED CONFIG)
add_executable(loop_race loop_race.cpp)
target_compile_features(loop_race PRIVATE cxx_std_17)
target_link_libraries(loop_race PRIVATE voxshell::runtime)
