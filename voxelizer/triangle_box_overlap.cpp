#include "voxelizer/triangle_box_overlap.h"

#include <algorithm>
#include <cmath>

namespace voxshell {
namespace {

constexpr double kTouch = 1e-12;  // relative contact tolerance

// Projects the triangle's vertices (relative to the box center) on axis and compares with the box's radius.
inline bool separated(Vec3 axis, Vec3 v0, Vec3 v1, Vec3 v2, Vec3 half, double scale) {
  const double p0 = dot(axis, v0), p1 = dot(axis, v1), p2 = dot(axis, v2);
  const double l1 = std::fabs(axis.x) + std::fabs(axis.y) + std::fabs(axis.z);
  const double r = half.x * std::fabs(axis.x) + half.y * std::fabs(axis.y) + half.z * std::fabs(axis.z) +
                   kTouch * l1 * scale;
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangle_box_overlap(Vec3 center, Vec3 half, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 v0 = a - center, v1 = b - center, v2 = c - center;
  const double scale = 1 + std::max({std::fabs(v0.x), std::fabs(v0.y), std::fabs(v0.z), std::fabs(v1.x),
                                     std::fabs(v1.y), std::fabs(v1.z), std::fabs(v2.x), std::fabs(v2.y),
                                     std::fabs(v2.z), half.x, half.y, half.z});
  // Box face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    const double t = half[k] + kTouch * scale;
    if (std::min({v0[k], v1[k], v2[k]}) > t || std::max({v0[k], v1[k], v2[k]}) < -t) return false;
  }
  const Vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3& e : {e0, e1, e2})
    for (const Vec3& u : axes)
      if (separated(cross(e, u), v0, v1, v2, half, scale)) return false;
  // Triangle plane.
  const Vec3 n = cross(e0, e1);
  const double d = dot(n, v0);
  const double r = half.x * std::fabs(n.x) + half.y * std::fabs(n.y) + half.z * std::fabs(n.z) +
                   kTouch * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)) * scale;
  return std::fabs(d) <= r;
}

TriangleVoxelTest::TriangleVoxelTest(Vec3 a0, Vec3 b0, Vec3 c0) {
  const Vec3 lo = vmin(a0, vmin(b0, c0));
  for (int q = 0; q < 3; ++q) o_[q] = int(std::floor(lo[q]));
  const Vec3 o{double(o_[0]), double(o_[1]), double(o_[2])};
  const Vec3 a = a0 - o, b = b0 - o, c = c0 - o;  // exact: integer shifts of nearby values
  const double scale =
      1 + std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z), std::fabs(b.x), std::fabs(b.y),
                    std::fabs(b.z), std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
  const Vec3 e[3] = {b - a, c - b, a - c};
  for (int q = 0; q < 3; ++q) {
    e_[q] = e[q];
    // The axes e x u have a zero component, and their other two are +-e's (l1: those two's magnitudes).
    const double l1[3] = {std::fabs(e[q].z) + std::fabs(e[q].y), std::fabs(e[q].z) + std::fabs(e[q].x),
                          std::fabs(e[q].y) + std::fabs(e[q].x)};
    for (int u = 0; u < 3; ++u) {
      auto along = [&](Vec3 v) {
        return u == 0 ? along_x(e[q], v) : u == 1 ? along_y(e[q], v) : along_z(e[q], v);
      };
      const double pa = along(a), pb = along(b), pc = along(c);
      lo_[3 * q + u] = std::min({pa, pb, pc});
      hi_[3 * q + u] = std::max({pa, pb, pc});
      radius_[3 * q + u] = 0.5 * l1[u] + kTouch * l1[u] * scale;
    }
  }
  n_ = cross(e[0], e[1]);
  n_dot_a_ = dot(n_, a);
  const double l1 = std::fabs(n_.x) + std::fabs(n_.y) + std::fabs(n_.z);
  n_radius_ = 0.5 * l1 + kTouch * l1 * scale;
}

}  // namespace voxshell
