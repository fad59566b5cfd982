// Which voxels that are not surface voxels are inside: in flood mode the exterior flood fill has decided, and
// this stage checks it against the generalized winding number on a sample (the fill leaks through holes); in
// winding mode the winding number decides every voxel (Barill et al. 2018: w >= 1/2 is inside).
#pragma once
#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "voxelizer/fast_winding_number.h"
#include "voxelizer/grid.h"
#include "voxelizer/voxel_state.h"
#include "voxelizer/voxelize.h"

namespace voxshell {

// winding: null only in flood mode on a closed surface (every edge with an even number of faces), which
// cannot leak: a face-adjacent step between voxel centers that crosses it crosses it inside one of the two
// closed voxel boxes, which scan conversion has therefore marked as surface. So there the check is skipped.
// Fills the report's leak fields and warnings. kCancelled if progress was cancelled.
Status classify_inside_outside(const GridSpec& g, SignMode sign, const FastWindingNumber* winding,
                               VoxelStates& state, VoxelizeReport& report, Progress& progress,
                               StageTimer& clock);

}  // namespace voxshell
