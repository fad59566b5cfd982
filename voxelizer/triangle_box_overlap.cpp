#include "voxelizer/triangle_box_overlap.h"

#include <algorithm>
#include <cmath>

namespace voxshell {
namespace {

// Projects the triangle's vertices (relative to the box centre) on axis and compares with the box's radius.
inline bool separated(Vec3 axis, Vec3 v0, Vec3 v1, Vec3 v2, Vec3 half) {
  const double p0 = dot(axis, v0), p1 = dot(axis, v1), p2 = dot(axis, v2);
  const double r = half.x * std::fabs(axis.x) + half.y * std::fabs(axis.y) + half.z * std::fabs(axis.z);
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangle_box_overlap(Vec3 centre, Vec3 half, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 v0 = a - centre, v1 = b - centre, v2 = c - centre;
  // Box face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > half[k] || std::max({v0[k], v1[k], v2[k]}) < -half[k]) return false;
  }
  const Vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3& e : {e0, e1, e2})
    for (const Vec3& u : axes)
      if (separated(cross(e, u), v0, v1, v2, half)) return false;
  // Triangle plane.
  const Vec3 n = cross(e0, e1);
  const double d = dot(n, v0);
  const double r = half.x * std::fabs(n.x) + half.y * std::fabs(n.y) + half.z * std::fabs(n.z);
  return std::fabs(d) <= r;
}

}  // namespace voxshell
