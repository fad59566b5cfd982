// Exact triangle / axis-aligned box overlap by the separating axis theorem.
// Follows T. Akenine-Moller, "Fast 3D Triangle-Box Overlap Testing", journal of graphics tools 6(1), 2001:
// 3 box face normals, the triangle normal, and the 9 cross products of triangle edges with box axes.
// Degenerate triangles (segments, points) need no special case: their zero-length axes cannot separate, and the
// remaining axes are the complete set for a segment or a point against a box.
#pragma once
#include "formats/vec3.h"

namespace voxshell {

// True if triangle (a,b,c) and the box centre +- half touch (closed sets: touching counts as overlap).
bool triangle_box_overlap(Vec3 centre, Vec3 half, Vec3 a, Vec3 b, Vec3 c);

}  // namespace voxshell
