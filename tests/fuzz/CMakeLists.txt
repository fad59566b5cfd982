# libFuzzer targets for every parser (clang: -DVOXSHELL_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++).
foreach(target fuzz_voxmap fuzz_pointshell fuzz_mesh)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_voxmap PRIVATE voxshell::runtime)
target_link_libraries(fuzz_pointshell PRIVATE voxshell::runtime)
target_link_libraries(fuzz_mesh PRIVATE voxshell_formats)
