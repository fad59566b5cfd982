# Benchmarks: figures quoted in RESULTS.md come from these programs.
add_executable(bench_voxelize bench_voxelize.cpp)
target_link_libraries(bench_voxelize PRIVATE voxshell_voxelizer voxshell_formats OpenVDB::openvdb)
target_compile_definitions(bench_voxelize PRIVATE VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
voxshell_warnings(bench_voxelize)
add_executable(bench_pointshell bench_pointshell.cpp)
target_link_libraries(bench_pointshell PRIVATE voxshell_pointshell)
target_compile_definitions(bench_pointshell PRIVATE VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
voxshell_warnings(bench_pointshell)
