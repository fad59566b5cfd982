// Inside/outside of a point from its closest point on a closed mesh, by the angle-weighted pseudonormal of
// the closest feature (J. A. Baerentzen & H. Aanaes, "Signed Distance Computation Using the Angle Weighted
// Pseudonormal", IEEE TVCG 11(3), 2005): face normal on a face, the sum of the incident face normals on an
// edge, the incidence-angle-weighted sum on a vertex. Exact for closed, consistently oriented manifolds; used
// for surface voxels in flood mode, where the mesh is expected to be watertight.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/point_triangle_distance.h"
#include "core/vec3.h"
#include "voxelizer/edge_runs.h"

namespace voxshell {

class PseudonormalSign {
 public:
  // flipped (optional, per triangle, e.g. from orient_faces()): faces whose normal is taken reversed. edges:
  // edge_runs(vertices.size(), triangles) if the caller has it (it is computed otherwise).
  PseudonormalSign(const std::vector<Vec3>& vertices, const std::vector<std::array<uint32_t, 3>>& triangles,
                   const std::vector<uint8_t>* flipped = nullptr, const EdgeRuns* edges = nullptr);
  // True if p lies inside, given the closest point on mesh triangle `triangle` and the feature that holds it.
  bool inside(Vec3 p, Vec3 closest, uint32_t triangle, TriFeature feature) const;
  // True if every edge (two distinct vertex indices) is shared by an even number of triangles: the surface
  // has no boundary, even counted mod 2 (non-manifold edges of four faces count as closed).
  bool closed() const { return closed_; }

 private:
  const std::vector<std::array<uint32_t, 3>>& tris_;
  std::vector<Vec3> face_n_, vertex_n_, edge_n_;  // edge_n_[3*t + e], e = AB, BC, CA
  bool closed_ = true;
};

}  // namespace voxshell
