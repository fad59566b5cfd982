// The chamfer methods' distance pass: the surface voxels seeded with their exact distance, then two raster
// passes of a chamfer mask (chamfer_distance.h, Borgefors 1996: <3,4,5> or 5x5x5) over the solid and its
// exterior band, then every value signed and clamped by its voxel's state.
#pragma once
#include "voxelizer/chamfer_distance.h"
#include "voxelizer/distance_pass.h"
#include "voxelizer/surface_seeds.h"

namespace voxshell {

// mask: kChamfer345 (method chamfer) or kChamfer5x5x5 (chamfer5).
Status chamfer_distance_pass(const DistancePassInput& in, const SurfaceSeeds& seeds, ChamferMask mask,
                             DistancePassOutput& out, StageTimer& clock);

}  // namespace voxshell
