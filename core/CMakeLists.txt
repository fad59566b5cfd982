# What every offline stage shares: Status, Vec3, Progress, warnings, the mesh type and its checks, timers and
# the process's memory figures. CGAL stays in self_intersections.cpp.
add_library(voxshell_core STATIC
  triangle_mesh.cpp
  mesh_check.cpp
  self_intersections.cpp
  proc_stats.cpp
  warning.cpp
)
target_include_directories(voxshell_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxshell_core PUBLIC voxshell::runtime TBB::tbb PRIVATE CGAL::CGAL)
voxshell_warnings(voxshell_core)
target_compile_options(voxshell_core PRIVATE -fno-math-errno)
