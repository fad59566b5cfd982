// What the three distance passes (exact_distance_pass.h, chamfer_distance_pass.h, edt_distance_pass.h) read
// and write: voxelize() assembles it from the stages before them (scan conversion, the flood fill or the
// winding numbers, the union's boundary). Each pass fills every voxel's stored value and turns the fill
// states into voxel classes, counting them.
#pragma once
#include <cstdint>
#include <vector>

#include "core/grid_vector.h"
#include "core/progress.h"
#include "core/stage_timer.h"
#include "core/status.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"
#include "voxelizer/sign_tests.h"
#include "voxelizer/signed_clamp.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

struct DistancePassInput {
  const GridSpec& grid;
  // flood mode: each row's voxels that are not exterior, from the fill (they hold every surface voxel); null
  // in winding mode.
  const std::vector<RowSpan>* solid;
  // The triangles distances are measured to (the union's boundary in union mode), and a tree of them (null
  // for chamfer and EDT outside union mode, whose surface voxels need none).
  const std::vector<Triangle>& prims;
  const TriangleBvh* bvh;
  const SignTests& signs;
  SignedClamp clamp;
  // The interior is what a flood fill from the grid's border did not reach (flood mode, no union), so that a
  // row's voxels between two neighbouring surface voxels are all interior or all exterior.
  bool flood_interior;
};

struct DistancePassOutput {
  VoxelStates& state;              // fill states in, voxel classes (vs_voxel_class) out
  GridVector<float>& values;       // the far exterior value everywhere in; the stored values, mesh units, out
  uint64_t counts[3] = {0, 0, 0};  // voxels of each class
};

}  // namespace voxshell
