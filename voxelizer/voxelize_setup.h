// voxelize()'s first stage: the options checked, the grid laid around the mesh, the mesh in grid-local
// coordinates, whether the union mode applies, and the memory the run will need against what there is.
#pragma once
#include <vector>

#include "core/status.h"
#include "core/triangle_mesh.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"
#include "voxelizer/voxelize.h"

namespace voxshell {

struct VoxelGeometry {
  GridSpec grid;
  std::vector<Vec3> vertices;       // grid-local, double
  std::vector<Triangle> triangles;  // grid-local, source = the mesh triangle
  bool use_union = false;           // UnionMode::kOn, or kAuto and parts overlap
};

// The options' fields that make no sense, named (Status::field()), and an empty mesh.
Status check_voxelize_options(const TriangleMesh& mesh, const VoxelizeOptions& options);

// Sets report.union_used and report.memory_estimate. kTooLarge when the estimate exceeds
// options.max_memory (or 90 % of the memory available).
StatusOr<VoxelGeometry> set_up_geometry(const TriangleMesh& mesh, const VoxelizeOptions& options,
                                        VoxelizeReport& report);

}  // namespace voxshell
