find_package(GTest REQUIRED)
find_library(XXHASH_LIB xxhash REQUIRED)

add_executable(voxshell_tests
  test_runtime.cpp
  test_geometry.cpp
  test_voxelize.cpp
  test_meshes.cpp
  test_cli.cpp
  test_pointshell.cpp
  test_contact.cpp
  test_dynamics.cpp
)
target_link_libraries(voxshell_tests PRIVATE voxshell_pointshell voxshell_voxelizer voxshell_formats OpenMeshCore draco::draco GTest::gtest_main ${XXHASH_LIB} TBB::tbb
  nlohmann_json::nlohmann_json)
add_dependencies(voxshell_tests voxshell)
target_compile_definitions(voxshell_tests PRIVATE
  VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes"
  VOXSHELL_CLI="$<TARGET_FILE:voxshell>")
voxshell_warnings(voxshell_tests)
target_include_directories(voxshell_tests PRIVATE /usr/include/draco)
include(GoogleTest)
gtest_discover_tests(voxshell_tests DISCOVERY_TIMEOUT 60)

# The haptic tick in its own program: it replaces the global allocation functions to count them.
add_executable(voxshell_sim_tests test_simulation.cpp)
target_link_libraries(voxshell_sim_tests PRIVATE voxshell_pointshell voxshell_voxelizer voxshell_formats GTest::gtest_main TBB::tbb)
target_compile_definitions(voxshell_sim_tests PRIVATE VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
voxshell_warnings(voxshell_sim_tests)
gtest_discover_tests(voxshell_sim_tests DISCOVERY_TIMEOUT 60)

# The numerical extremes (issue 5): every case of `voxshell bench stability` must meet its stated expectation.
add_test(NAME BenchStability.EveryCaseMeetsItsExpectation COMMAND voxshell bench stability --check)
