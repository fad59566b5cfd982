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
  // The pair test stops after self_intersection_budget() candidate pairs (boxes that overlap): a polygon
  // fanned into 200,000 triangles makes every box overlap every other. The counts are then a lower bound.
  bool self_intersections_complete = true;
  uint64_t self_intersection_candidates = 0;
  bool watertight = false;  // no boundary and no non-manifold edges
  double volume = 0;        // enclosed volume when watertight (absolute value of the signed volume)
  double signed_volume = 0;
};

MeshCheck check_mesh(const TriangleMesh& mesh, bool self_intersections = true);

// Candidate pairs the self-intersection test examines at most: 64 per triangle and 50 million more (about 15
// s on one core). Meshes of surfaces need 5 to 15 per triangle; CAD tessellations of long slivers far more
// (the shared Generic_Twin mesh: 1,763 per triangle, 35 million in all); a polygon fanned into n thin
// triangles n^2 / 2. Linear in the mesh, whatever its shape.
inline uint64_t self_intersection_budget(uint64_t triangles) {
  return 64 * triangles + 50000000;
}

struct SelfIntersections {
  uint64_t pairs = 0;       // intersecting pairs found
  uint64_t candidates = 0;  // pairs of overlapping boxes examined
  bool complete = false;    // false: the budget ran out first
};

// Counts intersecting pairs of non-degenerate triangles that are not neighbours meeting only at their shared
// vertex or edge, examining at most `budget` candidate pairs; fills per-triangle flags if given. In
// self_intersections.cpp (the CGAL translation unit).
SelfIntersections find_self_intersections(const TriangleMesh& mesh, std::vector<uint8_t>* flagged,
                                          uint64_t budget);

}  // namespace voxshell
