// The mesh readers (and an OBJ writer): files into the TriangleMesh every offline stage consumes.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/triangle_mesh.h"

namespace voxshell {

// Reads OBJ, STL (ASCII or binary), PLY (ASCII or binary), OFF (through OpenMesh), glTF 2.0 and GLB (through
// tinygltf, with Draco-compressed primitives and node transforms applied). The format is chosen by the file's
// extension. Vertices with bit-identical positions are merged (UV and normal seams split them in OBJ and
// glTF) and unreferenced vertices dropped; faces are kept as they are, degenerate or not. Polygons are fanned
// from their first corner (exact for convex polygons). Known limit: OpenMesh 9 parses coordinates as float32,
// so OBJ, STL, PLY and OFF positions carry float precision (about 1e-7 relative) from the file on; all later
// geometry is double. glTF positions are float32 by the format.
StatusOr<TriangleMesh> load_mesh(const std::string& path);

// Merges bit-identical vertices and drops unused ones, in place. Used by the readers; exposed for tests.
void weld_identical_vertices(TriangleMesh& mesh);

// Readers by format, used by load_mesh.
StatusOr<TriangleMesh> load_mesh_openmesh(const std::string& path, const std::string& ext);  // ext lower case
StatusOr<TriangleMesh> load_mesh_gltf(const std::string& path);

// OBJ writer with full double precision (tests write meshes in a second format with it).
Status write_mesh_obj(const TriangleMesh& mesh, const std::string& path);

// XXH64 of a file's bytes; 0 if it cannot be read.
uint64_t hash_file(const std::string& path);

}  // namespace voxshell
