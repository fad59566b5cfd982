find_package(GTest REQUIRED)
set(VOXSHELL_MESH_DIR "${PROJECT_SOURCE_DIR}/../shared/data/meshes" CACHE PATH
  "The shared test meshes (the environment variable VOXSHELL_MESH_DIR overrides it when the tests run)")
find_library(XXHASH_LIB xxhash REQUIRED)

add_executable(voxshell_tests
  test_runtime.cpp
  test_geometry.cpp
  test_voxelize.cpp
  test_voxelize_stages.cpp
  test_stability.cpp
  test_meshes.cpp
  test_cli.cpp
  test_pointshell.cpp
  test_contact.cpp
  test_dynamics.cpp
)
target_link_libraries(voxshell_tests PRIVATE voxshell_benchmarks voxshell_pointshell voxshell_voxelizer voxshell_formats OpenMeshCore draco::draco GTest::gtest_main ${XXHASH_LIB} TBB::tbb
  nlohmann_json::nlohmann_json)
add_dependencies(voxshell_tests voxshell)
target_compile_definitions(voxshell_tests PRIVATE
  VOXSHELL_MESH_DIR="${VOXSHELL_MESH_DIR}"
  VOXSHELL_CLI="$<TARGET_FILE:voxshell>")
voxshell_warnings(voxshell_tests)
include(GoogleTest)
gtest_discover_tests(voxshell_tests DISCOVERY_TIMEOUT 60)

# The haptic tick in its own program: it replaces the global allocation functions to count them.
add_executable(voxshell_sim_tests test_simulation.cpp)
target_link_libraries(voxshell_sim_tests PRIVATE voxshell_pointshell voxshell_voxelizer voxshell_formats GTest::gtest_main TBB::tbb)
target_compile_definitions(voxshell_sim_tests PRIVATE VOXSHELL_MESH_DIR="${VOXSHELL_MESH_DIR}")
voxshell_warnings(voxshell_sim_tests)
gtest_discover_tests(voxshell_sim_tests DISCOVERY_TIMEOUT 60)


# Reference outputs, pinned by hash (tests/reference_outputs.txt), on the portable code paths.
add_executable(voxshell_reference_tests test_reference_outputs.cpp)
target_link_libraries(voxshell_reference_tests PRIVATE voxshell_pointshell voxshell_voxelizer voxshell_formats
  GTest::gtest_main TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(voxshell_reference_tests PRIVATE VOXSHELL_MESH_DIR="${VOXSHELL_MESH_DIR}"
  VOXSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
voxshell_warnings(voxshell_reference_tests)
gtest_discover_tests(voxshell_reference_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT VOXSHELL_ISA=portable)
