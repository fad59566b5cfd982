# The voxshell command: thin glue, one file per subcommand.
add_executable(voxshell
  main.cpp
  cmd_check.cpp
  cmd_voxelize.cpp
  cmd_inspect.cpp
  cmd_query.cpp
  cmd_slice.cpp
  cmd_export.cpp
  cmd_pointshell.cpp
  cmd_force.cpp
  cmd_bench.cpp
  cmd_simulate.cpp
)
target_link_libraries(voxshell PRIVATE voxshell_benchmarks voxshell_pointshell voxshell_voxelizer voxshell_formats CLI11::CLI11
  nlohmann_json::nlohmann_json)
voxshell_warnings(voxshell)
install(TARGETS voxshell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
