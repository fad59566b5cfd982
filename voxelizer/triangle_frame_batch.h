// Squared distances from many points to prepared triangles (TriangleFrame), eight at a time with AVX-512
// where the CPU has it, a different triangle in every lane (gathered): the EDT's last pass measures every
// voxel against its nearest surface voxel's triangle, a different one almost every voxel. Branch-free: the
// face distance where the projection lies inside the triangle (barycentric signs from the same two dot
// products as frame_dist2()), else the least of the three edges' segment distances (the closest point of a
// triangle lies on its boundary when not inside); slivers and degenerate triangles, which frame_dist2() takes
// by their edges, have no face here either. Within rounding of frame_dist2() and closest_on_triangle()
// (tested), not bit for bit.
#pragma once
#include <cstdint>

#include "core/point_triangle_distance.h"

namespace voxshell {

// d2[c] = squared distance from (x[c] + 0.5, y, z) to *frames[c], c < n.
void frame_dist2_batch(const TriangleFrame* const* frames, const uint32_t* x, double y, double z, uint32_t n,
                       double* d2);

// Whether frame_dist2_batch() uses its eight-lane AVX-512 body on this CPU (else frame_dist2() a point at a
// time).
bool frame_dist2_batch_avx512();

}  // namespace voxshell
