find_package(GTest REQUIRED)
find_library(XXHASH_LIB xxhash REQUIRED)

add_executable(voxshell_tests
  test_runtime.cpp
  test_geometry.cpp
  test_voxelize.cpp
  test_meshes.cpp
  test_cli.cpp
)
target_link_libraries(voxshell_tests PRIVATE voxshell_voxelizer voxshell_formats GTest::gtest_main ${XXHASH_LIB} TBB::tbb
  nlohmann_json::nlohmann_json)
add_dependencies(voxshell_tests voxshell)
target_compile_definitions(voxshell_tests PRIVATE
  VOXSHELL_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes"
  VOXSHELL_CLI="$<TARGET_FILE:voxshell>")
voxshell_warnings(voxshell_tests)
include(GoogleTest)
gtest_discover_tests(voxshell_tests DISCOVERY_TIMEOUT 60)
