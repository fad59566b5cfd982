# Offline voxmap stage: one algorithm per file.
add_library(voxshell_voxelizer STATIC
  grid.cpp
  grid_triangles.cpp
  triangle_box_overlap.cpp
  closest_triangle_bvh.cpp
  closest_triangle_block.cpp
  fast_winding_number.cpp
  edge_runs.cpp
  orient_faces.cpp
  pseudonormal_sign.cpp
  scan_convert.cpp
  flood_fill.cpp
  voxel_state.cpp
  surface_voxel_distance.cpp
  chamfer_distance.cpp
  euclidean_distance_transform.cpp
  triangle_frame_batch.cpp
  union_boundary.cpp
  sign_tests.cpp
  voxelize_setup.cpp
  band_dilation.cpp
  surface_seeds.cpp
  inside_outside.cpp
  union_surface.cpp
  exact_distance_pass.cpp
  chamfer_distance_pass.cpp
  edt_distance_pass.cpp
  voxelize.cpp
)
target_include_directories(voxshell_voxelizer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxshell_voxelizer PUBLIC voxshell_core voxshell_formats TBB::tbb)
voxshell_warnings(voxshell_voxelizer)
# Nothing here reads errno after a math function: without the flag every sqrt carries a branch to the library
# call that would set it, and no loop with a sqrt vectorises.
target_compile_options(voxshell_voxelizer PRIVATE -fno-math-errno)
