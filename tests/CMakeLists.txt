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
  test_mesh_readers.cpp
  test_hostile_input.cpp
  openmesh_reader.cpp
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

# The examples (examples/), run on a voxmap and a point shell of the bundled spot that the CLI makes first.
set(example_dir ${CMAKE_CURRENT_BINARY_DIR}/example_inputs)
file(MAKE_DIRECTORY ${example_dir})
add_test(NAME Examples.MakeVoxmap COMMAND voxshell voxelize ${PROJECT_SOURCE_DIR}/examples/spot.obj
  -o ${example_dir}/spot.vxm --resolution 48 -q)
add_test(NAME Examples.MakePointShell COMMAND voxshell pointshell ${PROJECT_SOURCE_DIR}/examples/spot.obj
  -o ${example_dir}/spot.vps --points 3000 --mass 0.2 -q)
set_tests_properties(Examples.MakeVoxmap Examples.MakePointShell PROPERTIES FIXTURES_SETUP example_inputs)
add_test(NAME Examples.ContactForceC COMMAND contact_force_c ${example_dir}/spot.vxm ${example_dir}/spot.vps)
set_tests_properties(Examples.ContactForceC PROPERTIES FIXTURES_REQUIRED example_inputs
  PASS_REGULAR_EXPRESSION "contacts [1-9][0-9]* of 3[0-9][0-9][0-9] points")
add_test(NAME Examples.HapticTickCpp COMMAND haptic_tick_cpp ${example_dir}/spot.vxm ${example_dir}/spot.vps)
set_tests_properties(Examples.HapticTickCpp PROPERTIES FIXTURES_REQUIRED example_inputs
  PASS_REGULAR_EXPRESSION "contacts [1-9]")

# The runtime exports its API (VS_API) and nothing else: the list is runtime/exported_symbols.txt.
add_test(NAME Runtime.ExportsOnlyTheApi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exported_symbols.sh
  $<TARGET_FILE:voxshell_runtime> ${PROJECT_SOURCE_DIR}/runtime/exported_symbols.txt)
