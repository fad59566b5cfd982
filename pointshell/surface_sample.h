// A point on a mesh's surface and the triangle it lies on (whose face normal it carries).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "formats/mesh.h"

namespace voxshell {

struct SurfaceSample {
  Vec3 p;             // mesh units
  uint32_t triangle;  // index into the mesh's triangles
};

// Unit face normals, oriented so that they point into the solid: the mesh's counter-clockwise normals,
// negated, and flipped again when the mesh's signed volume says that its faces turn inwards. Zero for
// degenerate faces.
inline std::vector<Vec3> inward_face_normals(const TriangleMesh& mesh, bool faces_turn_inwards) {
  std::vector<Vec3> n(mesh.triangles.size());
  for (size_t t = 0; t < n.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 c =
        cross(mesh.vertices[tri[1]] - mesh.vertices[tri[0]], mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const double len = norm(c);
    n[t] = len > 0 ? c * ((faces_turn_inwards ? 1.0 : -1.0) / len) : Vec3{0, 0, 0};
  }
  return n;
}

}  // namespace voxshell
