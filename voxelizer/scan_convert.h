// Surface scan conversion: every voxel whose closed box a triangle touches becomes a surface voxel.
// Each triangle's bounding range of voxels is split recursively (longest axis in half) and every sub-box is
// tested with the exact separating-axis test (triangle_box_overlap.h), so a large slanted CAD triangle costs
// in proportion to the voxels it touches, not to the volume of its bounding box. Ranges of at most 64 voxels
// are tested voxel by voxel with the triangle's axes set up once.
#pragma once
#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "core/status.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

struct SurfaceHit {
  uint32_t triangle;  // index into the triangle list
  uint64_t voxel;     // linear voxel index
};

// tris are in grid-local coordinates. Sets state[v] = kSurface for touched voxels (other entries unchanged).
// hits, if given, receives every (triangle, voxel) pair, in no particular order.
Status scan_convert(const GridSpec& grid, const std::vector<Triangle>& tris, VoxelStates& state,
                    std::vector<SurfaceHit>* hits, Progress& progress);

}  // namespace voxshell
