// Bounding-volume hierarchy for nearest-triangle queries, built once and queried many times (read-only, so
// queries may run on any number of threads). Median split on the longest centroid axis, at most 4 triangles a
// leaf, nodes in depth-first order; queries visit the nearer child first and prune every box farther than the
// best distance so far, which a caller seeds with a hint (the neighbouring voxel's triangle) or a band limit.
#pragma once
#include <cstdint>
#include <vector>

#include "formats/vec3.h"
#include "voxelizer/point_triangle_distance.h"

namespace voxshell {

struct Triangle {
  Vec3 a, b, c;
  uint32_t source = 0;  // index of the mesh triangle it came from
  bool degenerate = false;
};

class TriangleBvh {
 public:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;

  explicit TriangleBvh(std::vector<Triangle> triangles);

  struct Hit {
    double dist2;
    uint32_t triangle;  // index into triangles(), kNone when nothing is nearer than the limit
    Vec3 point;
    TriFeature feature;
  };

  // The nearest triangle to p among those strictly closer than sqrt(limit2). hint (or kNone) is tried first.
  Hit nearest(Vec3 p, double limit2, uint32_t hint = kNone) const;

  const std::vector<Triangle>& triangles() const { return tris_; }

 private:
  struct Node {
    Vec3 lo, hi;
    uint32_t first_or_right;  // leaf: first triangle; inner: index of the right child (left is this + 1)
    uint32_t count;           // > 0 for a leaf
  };
  uint32_t build(uint32_t begin, uint32_t end, const std::vector<Vec3>& centroids, std::vector<uint32_t>& order);

  std::vector<Triangle> tris_;
  struct Sphere {
    Vec3 centre;
    double radius;
  };
  std::vector<Sphere> spheres_;  // per triangle: a cheap reject before the exact closest-point test
  std::vector<Node> nodes_;
};

inline double box_dist2(Vec3 p, Vec3 lo, Vec3 hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    double d = lo[k] - p[k];
    if (d > 0) {
      d2 += d * d;
    } else {
      d = p[k] - hi[k];
      if (d > 0) d2 += d * d;
    }
  }
  return d2;
}

}  // namespace voxshell
