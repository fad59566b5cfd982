// OpenMesh's readers behind voxshell's mesh type, as a reference in tests (tests/openmesh_reader.cpp).
#pragma once
#include <string>

#include "core/status.h"
#include "core/triangle_mesh.h"

namespace voxshell {

// OBJ, STL, PLY or OFF by the path's extension; vertices as the file lists them (not welded).
StatusOr<TriangleMesh> load_mesh_openmesh(const std::string& path);

}  // namespace voxshell
