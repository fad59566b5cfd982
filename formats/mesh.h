// The mesh readers (and an OBJ writer): files into the TriangleMesh every offline stage consumes.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "core/triangle_mesh.h"

namespace voxshell {

// The most triangles one file may produce (after fanning polygons and instancing glTF meshes): 2^28, 6 GiB
// of mesh with its vertices; a scene past it is refused with the number rather than exhausting memory.
inline constexpr uint64_t kMaxMeshTriangles = uint64_t(1) << 28;

struct MeshReadOptions {
  // glTF buffers named by URI must be regular files under this folder (after resolving links); empty: the
  // glTF file's own folder. Data URIs are always allowed.
  std::string uri_root;
  uint64_t max_triangles = kMaxMeshTriangles;
};

// Reads OBJ, STL (ASCII or binary), PLY (ASCII or binary), OFF (formats/mesh_obj.cpp, mesh_stl.cpp,
// mesh_ply.cpp, mesh_off.cpp), glTF 2.0 and GLB (formats/mesh_gltf.cpp: tinygltf for the JSON, Draco for
// KHR_draco_mesh_compression, node transforms applied). The format is chosen by the file's extension.
// Positions are parsed in double (glTF's are float32 by the format) and must be finite within
// +-kMaxMeshCoordinate; every face corner must exist; faces need 3 corners. Vertices with bit-identical
// positions are merged (UV and normal seams split them in OBJ and glTF) and unreferenced vertices dropped;
// faces are kept as they are, degenerate or not. Polygons are fanned from their first corner (exact for
// convex polygons). Reading is linear in the file's size; nothing is allocated before the counts a file
// declares are checked against its size.
StatusOr<TriangleMesh> load_mesh(const std::string& path, const MeshReadOptions& options = {});

// The same from bytes in memory: ext (lower case, no dot) picks the format, path names the file in messages
// and, for glTF, the folder its URIs are resolved in. source_hash is left 0.
StatusOr<TriangleMesh> parse_mesh(std::string_view bytes, const std::string& path, const std::string& ext,
                                  const MeshReadOptions& options = {});

// Merges bit-identical vertices and drops unused ones, in place. Used by the readers; exposed for tests.
void weld_identical_vertices(TriangleMesh& mesh);

// The glTF reader, used by parse_mesh.
StatusOr<TriangleMesh> parse_gltf(std::string_view bytes, const std::string& path, bool binary,
                                  const MeshReadOptions& options);

// OBJ writer with full double precision (tests write meshes in a second format with it).
Status write_mesh_obj(const TriangleMesh& mesh, const std::string& path);

// XXH64 of a file's bytes; 0 if it cannot be read.
uint64_t hash_file(const std::string& path);

}  // namespace voxshell
