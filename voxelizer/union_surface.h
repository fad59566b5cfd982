// Union mode's stage (union_boundary.h has the method): the mesh's parts, the boundary of their union as the
// triangles distances are measured to, the buried surface voxels made interior, and the shortcut by which a
// union that no face crosses is signed by pseudonormals instead of the parts' winding numbers.
#pragma once
#include <memory>
#include <vector>

#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "core/triangle_mesh.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/sign_tests.h"
#include "voxelizer/voxelize.h"
#include "voxelizer/voxelize_setup.h"

namespace voxshell {

// hits: scan conversion's (triangle, voxel) pairs, consumed. Sets signs' parts (and pseudonormals where they
// apply), turns buried surface voxels to kOpen in state, fills the report's union fields and returns the tree
// of the union's boundary. kInvalidInput when every face is buried.
StatusOr<std::unique_ptr<TriangleBvh>> union_surface(const TriangleMesh& mesh, const VoxelGeometry& geo,
                                                     std::vector<SurfaceHit>& hits, SignTests& signs,
                                                     VoxelStates& state, VoxelizeReport& report,
                                                     Progress& progress, StageTimer& clock);

}  // namespace voxshell
