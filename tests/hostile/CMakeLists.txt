# The malformed corpus: its generator (also seeding the fuzzers, scripts/fuzz), and the runner that puts every
# file through every command that reads it (ctest: HostileCorpus).
add_executable(voxshell_hostile_corpus make_corpus.cpp)
target_link_libraries(voxshell_hostile_corpus PRIVATE voxshell_pointshell voxshell_voxelizer voxshell_formats TBB::tbb)
target_include_directories(voxshell_hostile_corpus PRIVATE ${PROJECT_SOURCE_DIR})
voxshell_warnings(voxshell_hostile_corpus)
if(NOT VOXSHELL_BUILD_TESTS)
  return()
endif()
add_test(NAME HostileCorpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_corpus $<TARGET_FILE:voxshell>
  $<TARGET_FILE:voxshell_hostile_corpus> ${VOXSHELL_MESH_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
# Under the sanitizers: ASan's memory limits instead of an address-space limit, and twice the time a run.
if(VOXSHELL_SANITIZE)
  set(voxshell_corpus_env VOXSHELL_CORPUS_SANITIZED=1 VOXSHELL_CORPUS_TIMEOUT=60)
endif()
set_tests_properties(HostileCorpus PROPERTIES TIMEOUT 2400 SKIP_RETURN_CODE 77 ENVIRONMENT "${voxshell_corpus_env}")
