// Generalized winding number of a triangle soup, evaluated fast.
// Follows G. Barill, N. Dickson, R. Schmidt, D. Levin, A. Jacobson, "Fast Winding Numbers for Soups and
// Clouds", SIGGRAPH 2018: a BVH whose nodes carry the first-order (dipole) expansion of their triangles'
// solid angle; a node farther than beta times its radius contributes its dipole term, nearer nodes recurse,
// and leaves sum exact solid angles (A. Van Oosterom & J. Strackee, IEEE Trans. Biomed. Eng. 30(2), 1983). w
// is 1 inside and 0 outside a closed, outward-oriented surface, and degrades gracefully across holes.
// Accuracy: the dipole term lumps a node's triangles at their area-weighted centroid, so a far node is off by
// about (r/d)^2/4 of its contribution; at beta = 2 the total is within a few percent of exact, and points
// near the surface are summed exactly. Callers threshold w at 1/2 (inside/outside) or far from it.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace voxshell {

class FastWindingNumber {
 public:
  // beta: accuracy parameter (Barill et al. use 2); larger is more exact and slower.
  FastWindingNumber(const std::vector<Vec3>& vertices, const std::vector<std::array<uint32_t, 3>>& triangles,
                    double beta = 2.0);
  FastWindingNumber() = default;  // no triangles: 0 everywhere
  double operator()(Vec3 q) const;
  // Exact sum over all triangles (for tests).
  double exact(Vec3 q) const;

 private:
  struct Node {
    Vec3 lo, hi;
    Vec3 center;       // area-weighted centroid
    Vec3 area_normal;  // sum of triangle area vectors (half cross products)
    double radius2;    // squared radius about center enclosing the node's vertices
    uint32_t first_or_right, count;
  };
  static uint32_t node_count(uint32_t n);
  void build(uint32_t begin, uint32_t end, uint32_t index, const std::vector<Vec3>& centroids,
             const std::vector<Vec3>& area_normal);
  std::vector<Vec3> a_, b_, c_;
  std::vector<uint32_t> order_;  // build only
  std::vector<Node> nodes_;
  double beta2_ = 4.0;
};

// Solid angle of triangle (a,b,c) seen from q, over 4 pi (positive when q is behind the triangle's normal).
double triangle_winding(Vec3 q, Vec3 a, Vec3 b, Vec3 c);

}  // namespace voxshell
