# The benchmarks: a library of harnesses (what `voxshell bench` runs, and the OpenVDB reference row), always
# built since the CLI's thin bench subcommands call it, and the benchmark programs, under
# VOXSHELL_BUILD_BENCHMARKS. Figures quoted in RESULTS.md come from these.
add_library(voxshell_benchmarks STATIC
  accuracy_bench.cpp
  forces_bench.cpp
  runtime_bench.cpp
  stalls_bench.cpp
  openvdb_reference.cpp
)
target_include_directories(voxshell_benchmarks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxshell_benchmarks PUBLIC voxshell_pointshell voxshell_voxelizer voxshell_formats
  nlohmann_json::nlohmann_json TBB::tbb PRIVATE OpenVDB::openvdb)
voxshell_warnings(voxshell_benchmarks)

if(VOXSHELL_BUILD_BENCHMARKS)
  foreach(bench bench_voxelize bench_pointshell bench_stages bench_memory)
    add_executable(${bench} ${bench}.cpp)
    target_link_libraries(${bench} PRIVATE voxshell_benchmarks)
    target_compile_definitions(${bench} PRIVATE VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
    voxshell_warnings(${bench})
  endforeach()
endif()
