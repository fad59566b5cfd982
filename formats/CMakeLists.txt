# Readers and writers. Heavy third-party headers stay in one translation unit each.
add_library(voxshell_formats STATIC
  atomic_file.cpp
  mesh.cpp
  mesh_builder.cpp
  mesh_obj.cpp
  mesh_stl.cpp
  mesh_ply.cpp
  mesh_off.cpp
  mesh_gltf.cpp
  voxmap_file.cpp
  pointshell_file.cpp
  pointcloud_draco.cpp
  vdb_file.cpp
  png_image.cpp
  describe.cpp
  voxmap_slice.cpp
)
target_include_directories(voxshell_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxshell_formats PUBLIC voxshell_core voxshell::runtime nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF draco::draco
  OpenVDB::openvdb)
target_include_directories(voxshell_formats PRIVATE /usr/include/stb)
voxshell_warnings(voxshell_formats)
# tinygltf and Draco are third-party code compiled in mesh_gltf.cpp; their warnings are not ours.
set_source_files_properties(mesh_gltf.cpp png_image.cpp pointcloud_draco.cpp PROPERTIES COMPILE_OPTIONS "-w")
