// The chamfer and EDT passes' seeds: every surface voxel with its exact distance to the surface, its nearest
// triangle and which side of the surface its center lies on (surface_voxel_distance.h finds the distances by
// scattering triangles; sign_tests.h the sides).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "core/status.h"
#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/grid.h"
#include "voxelizer/sign_tests.h"
#include "voxelizer/signed_clamp.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {

struct SurfaceSeeds {
  std::vector<uint64_t> voxels;  // the surface voxels, raster order
  std::vector<size_t>
      row_start;  // ny * nz + 1: row j + k * ny holds voxels[row_start[row] .. row_start[row + 1])
  std::vector<uint32_t> triangle;  // per seed: its nearest triangle (an index into the triangles measured to)
  std::vector<float> distance;     // per seed: the exact distance from its center, voxels
  std::vector<uint8_t> inside;     // per seed: its center is inside

  bool found() const { return !row_start.empty(); }
  size_t size() const { return voxels.size(); }
};

// The seeds of the surface voxels in `state` (solid: the flood fill's spans of each row, which hold them all;
// or null), measured to `on` (grid-local) with `tree` (its triangles, or null: the distances need no tree but
// for voxels no triangle comes near) and signed by `signs`. Status kCancelled if progress was cancelled.
Status find_surface_seeds(const GridSpec& g, const VoxelStates& state, const std::vector<RowSpan>* solid,
                          const std::vector<Triangle>& on, const TriangleBvh* tree, const SignTests& signs,
                          Progress& progress, SurfaceSeeds* out);

// values[seed] = its distance, signed and clamped (mesh units), for every seed: the last step of the chamfer
// and EDT passes, which write the surface voxels' values as 0 or unsigned before it.
void store_seeds(const SurfaceSeeds& seeds, SignedClamp clamp, float* values);

}  // namespace voxshell
