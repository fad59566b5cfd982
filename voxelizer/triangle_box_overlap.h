// Exact triangle / axis-aligned box overlap by the separating axis theorem.
// Follows T. Akenine-Moller, "Fast 3D Triangle-Box Overlap Testing", journal of graphics tools 6(1), 2001:
// 3 box face normals, the triangle normal, and the 9 cross products of triangle edges with box axes.
// Degenerate triangles (segments, points) need no special case: their zero-length axes cannot separate, and
// the remaining axes are the complete set for a segment or a point against a box.
#pragma once
#include <cmath>

#include "core/vec3.h"

namespace voxshell {

// True if triangle (a,b,c) and the box center +- half touch (closed sets: touching counts as overlap; contact
// within 1e-12 of the coordinates' magnitude counts too, against rounding).
bool triangle_box_overlap(Vec3 center, Vec3 half, Vec3 a, Vec3 b, Vec3 c);

// The same test against many unit voxels [i,i+1]x[j,j+1]x[k,k+1] of one triangle, with the triangle's side of
// every axis computed once (the set-up of M. Schwarz and H.-P. Seidel, "Fast parallel surface and solid
// voxelization on GPUs", SIGGRAPH Asia 2010): per voxel, one dot product for the plane and one for each of
// the 9 edge axes. The box-face axes are not tested: callers only ask about voxels within the triangle's
// bounding range. Coordinates are taken relative to an integer corner near the triangle, so that voxel
// centers stay exact and small, and contact within 1e-12 (relative) counts as touching: the faces of a mesh's
// bounding box lie exactly on voxel faces, and such contacts must not be lost to rounding.
class TriangleVoxelTest {
 public:
  TriangleVoxelTest(Vec3 a, Vec3 b, Vec3 c);
  bool overlaps(int i, int j, int k) const {
    bool hit = false;
    row(j, k, i, i, [&](int) { hit = true; });
    return hit;
  }

  // fn(i) for every i in [i0, i1] whose voxel (i, j, k) the triangle touches: what does not depend on i once
  // a row.
  template <class Fn>
  void row(int j, int k, int i0, int i1, Fn&& fn) const {
    const double cy = double(j - o_[1]) + 0.5, cz = double(k - o_[2]) + 0.5;
    const Vec3 yz{0, cy, cz};
    double ex_cz[3], ex_cy[3];
    for (int q = 0; q < 3; ++q) {
      const double p = along_x(e_[q], yz);
      if (lo_[3 * q] - p > radius_[3 * q] || hi_[3 * q] - p < -radius_[3 * q]) return;  // no i can pass
      ex_cz[q] = e_[q].x * cz, ex_cy[q] = e_[q].x * cy;
    }
    const double ny_cy = n_.y * cy, nz_cz = n_.z * cz;
    for (int i = i0; i <= i1; ++i) {
      const double cx = double(i - o_[0]) + 0.5;
      if (std::fabs((n_.x * cx + ny_cy) + nz_cz - n_dot_a_) > n_radius_) continue;
      bool in = true;
      for (int q = 0; q < 3 && in; ++q) {
        const double py = ex_cz[q] - e_[q].z * cx, pz = e_[q].y * cx - ex_cy[q];
        const int a = 3 * q;
        in = !(lo_[a + 1] - py > radius_[a + 1] || hi_[a + 1] - py < -radius_[a + 1]) &&
             !(lo_[a + 2] - pz > radius_[a + 2] || hi_[a + 2] - pz < -radius_[a + 2]);
      }
      if (in) fn(i);
    }
  }

  // v's projection on the axis e x u for the unit vectors u = x, y, z: dot(cross(e, u), v) with the zero
  // component left out, the same to the bit (x * 0 adds nothing, and the other two terms keep their order).
  static double along_x(Vec3 e, Vec3 v) { return e.z * v.y - e.y * v.z; }
  static double along_y(Vec3 e, Vec3 v) { return e.x * v.z - e.z * v.x; }
  static double along_z(Vec3 e, Vec3 v) { return e.y * v.x - e.x * v.y; }

 private:
  int o_[3];
  Vec3 n_, e_[3];                                          // the triangle's normal and edges
  double n_dot_a_, n_radius_, lo_[9], hi_[9], radius_[9];  // radii include the touching tolerance
};

}  // namespace voxshell
