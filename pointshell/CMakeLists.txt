# Offline point-shell stage: one method per file.
add_library(voxshell_pointshell STATIC
  mass_properties.cpp
  voxel_sampling.cpp
  poisson_sampling.cpp
  coverage.cpp
  sphere_hierarchy.cpp
  point_shell.cpp
)
target_include_directories(voxshell_pointshell PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxshell_pointshell PUBLIC voxshell_voxelizer voxshell_formats TBB::tbb)
voxshell_warnings(voxshell_pointshell)
