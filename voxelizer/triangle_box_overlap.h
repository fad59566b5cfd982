// Exact triangle / axis-aligned box overlap by the separating axis theorem.
// Follows T. Akenine-Moller, "Fast 3D Triangle-Box Overlap Testing", journal of graphics tools 6(1), 2001:
// 3 box face normals, the triangle normal, and the 9 cross products of triangle edges with box axes.
// Degenerate triangles (segments, points) need no special case: their zero-length axes cannot separate, and the
// remaining axes are the complete set for a segment or a point against a box.
#pragma once
#include <cmath>

#include "formats/vec3.h"

namespace voxshell {

// True if triangle (a,b,c) and the box centre +- half touch (closed sets: touching counts as overlap; contact
// within 1e-12 of the coordinates' magnitude counts too, against rounding).
bool triangle_box_overlap(Vec3 centre, Vec3 half, Vec3 a, Vec3 b, Vec3 c);

// The same test against many unit voxels [i,i+1]x[j,j+1]x[k,k+1] of one triangle, with the triangle's side of every
// axis computed once (the set-up of M. Schwarz and H.-P. Seidel, "Fast parallel surface and solid voxelization on
// GPUs", SIGGRAPH Asia 2010): per voxel, one dot product for the plane and one for each of the 9 edge axes. The
// box-face axes are not tested: callers only ask about voxels within the triangle's bounding range.
// Coordinates are taken relative to an integer corner near the triangle, so that voxel centres stay exact and
// small, and contact within 1e-12 (relative) counts as touching: the faces of a mesh's bounding box lie exactly on
// voxel faces, and such contacts must not be lost to rounding.
class TriangleVoxelTest {
 public:
  TriangleVoxelTest(Vec3 a, Vec3 b, Vec3 c);
  bool overlaps(int i, int j, int k) const {
    const Vec3 centre{double(i - o_[0]) + 0.5, double(j - o_[1]) + 0.5, double(k - o_[2]) + 0.5};
    if (std::fabs(dot(n_, centre) - n_dot_a_) > n_radius_) return false;
    for (int e = 0; e < 9; ++e) {
      const double pc = dot(axis_[e], centre);
      if (lo_[e] - pc > radius_[e] || hi_[e] - pc < -radius_[e]) return false;
    }
    return true;
  }

 private:
  int o_[3];
  Vec3 n_, axis_[9];
  double n_dot_a_, n_radius_, lo_[9], hi_[9], radius_[9];  // radii include the touching tolerance
};

}  // namespace voxshell
