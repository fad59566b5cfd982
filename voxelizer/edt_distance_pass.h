// The EDT method's distance pass: each voxel's nearest surface voxel by an exact Euclidean distance transform
// of the surface voxels (euclidean_distance_transform.h, Felzenszwalb & Huttenlocher 2012), then the distance
// from the voxel's center to that surface voxel's nearest triangle: a true distance to the surface, so never
// below exact, and at most sqrt(3) voxels above it (the nearest surface voxel's center is within sqrt(3)/2 of
// the surface, and of the voxel's true nearest surface point's voxel). The transform runs in the distance
// grid's own words; each row it finishes becomes distances (a batch of triangle distances at a time,
// triangle_frame_batch.h) and voxel classes while it is in cache.
#pragma once
#include "voxelizer/distance_pass.h"
#include "voxelizer/surface_seeds.h"

namespace voxshell {

// seeds: the surface voxels' seeds, measured to in.prims. Status kTooLarge for 2^32 - 2 seeds or more.
Status edt_distance_pass(const DistancePassInput& in, const SurfaceSeeds& seeds, DistancePassOutput& out,
                         StageTimer& clock);

}  // namespace voxshell
