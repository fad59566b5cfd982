// What `voxshell check` reports about a mesh: size, topology (boundary and non-manifold edges, orientation),
// degenerate and duplicate faces, self-intersections (CGAL, exact predicates) and, when closed, the volume.
#pragma once
#include <cstdint>
#include <vector>

#include "core/triangle_mesh.h"

namespace voxshell {

struct MeshCheck {
  uint64_t triangles = 0, vertices = 0;
  Vec3 bbox_min, bbox_max;
  uint64_t components = 0;
  uint64_t boundary_edges = 0;      // edges with one incident face
  uint64_t non_manifold_edges = 0;  // edges with more than two
  uint64_t inconsistent_edges = 0;  // two faces that traverse their shared edge the same way
  uint64_t degenerate_triangles = 0;
  uint64_t duplicate_triangles = 0;  // same three vertices as an earlier face
  uint64_t self_intersecting_pairs = 0, self_intersecting_triangles = 0;
  bool watertight = false;  // no boundary and no non-manifold edges
  double volume = 0;        // enclosed volume when watertight (absolute value of the signed volume)
  double signed_volume = 0;
};

MeshCheck check_mesh(const TriangleMesh& mesh, bool self_intersections = true);

// Counts intersecting pairs of non-degenerate triangles that are not neighbours meeting only at their shared
// vertex or edge; fills per-triangle flags if given. In self_intersections.cpp (the CGAL translation unit).
uint64_t find_self_intersections(const TriangleMesh& mesh, std::vector<uint8_t>* flagged);

}  // namespace voxshell
