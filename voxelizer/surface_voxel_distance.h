// Exact distance from the center of every surface voxel to the nearest triangle, by scattering triangles
// rather than gathering with a tree: a surface voxel touches some triangle, so its nearest triangle lies
// within sqrt(3)/2 of its center (the half-diagonal of a voxel), and enumerating, for each triangle, the
// surface-voxel centers in its box grown by sqrt(3)/2 finds every triangle that close. Work is split into
// slabs of z-slices, each slab owning its voxels, so no two threads write the same answer and no atomics are
// needed.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "core/progress.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"

namespace voxshell {

// seeds: the surface voxels' indices in raster order; row_start (ny * nz + 1 entries): seeds of row j + k *
// ny are seeds[row_start[row] .. row_start[row + 1]). Calls done(s, hit) once for every seed s with the
// nearest of tris (grid-local voxel units) and, among equidistant ones, the lowest index: what
// TriangleBvh::nearest( center, +inf) over tris returns. The calls come from the worker threads, for
// different seeds at once, each as soon as its seed's answer is final (while the slab's triangles are still
// in cache). A seed that no triangle comes within sqrt(3)/2 of (a voxel the caller calls surface for another
// reason) is decided by a tree: bvh if given (it must hold tris, in that order), else one built from tris on
// demand (whose choice among equidistant triangles follows its own order). Cancellable through progress (some
// seeds then get no call; check progress.cancelled()).
void surface_voxel_distance(const GridSpec& g, const std::vector<Triangle>& tris, const TriangleBvh* bvh,
                            const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                            Progress& progress,
                            const std::function<void(size_t, const TriangleBvh::Hit&)>& done);

// The same, collected: hit s belongs to seed s.
std::vector<TriangleBvh::Hit> surface_voxel_distance(const GridSpec& g, const std::vector<Triangle>& tris,
                                                     const TriangleBvh* bvh,
                                                     const std::vector<uint64_t>& seeds,
                                                     const std::vector<size_t>& row_start,
                                                     Progress& progress);

}  // namespace voxshell
