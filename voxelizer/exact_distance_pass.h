// The exact method's distance pass: at every voxel center that needs a value (surface, interior, and the
// exterior band) the distance to the nearest triangle, in double precision, through the BVH, 4 x 2 x 2 voxels
// at a time (TriangleBvh::nearest_block: one traversal for the block, the triangles of the previous block
// tried first). Interior and band voxels stop searching at their clamp; surface voxels are signed by
// SignTests::surface_inside().
#pragma once
#include "voxelizer/distance_pass.h"

namespace voxshell {

// in.bvh must hold in.prims. Status kCancelled if progress was cancelled (values then partly filled).
Status exact_distance_pass(const DistancePassInput& in, DistancePassOutput& out, Progress& progress,
                           StageTimer& clock);

}  // namespace voxshell
