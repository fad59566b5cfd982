// Exact Euclidean distance transform with feature (nearest-seed) transform, in linear time by three separable
// passes of lower envelopes of parabolas (P. Felzenszwalb & D. Huttenlocher, "Distance Transforms of Sampled
// Functions", Theory of Computing 8, 2012). Each voxel receives the seed voxel whose centre is nearest to its own.
#pragma once
#include <cstdint>
#include <vector>

#include "formats/grid_vector.h"
#include "voxelizer/grid.h"

namespace voxshell {

constexpr uint32_t kNoSeed = 0xFFFFFFFFu;

constexpr uint32_t kNoDistance = 0xFFFFFFFFu;
constexpr uint32_t kFar = 0xFFFFFFFEu;  // squared distances saturate here (65535 voxels)

// seed_of[v]: the seed's id at seed voxels, kNoSeed elsewhere; on return, the id of the nearest seed (ties
// broken arbitrarily), kNoSeed only if there are no seeds. dist2, if given, gets the squared voxel distance to it
// (kNoDistance without seeds). Exact while squared distances stay below kFar.
void edt_nearest_seed(const GridSpec& grid, std::vector<uint32_t>& seed_of, GridVector<uint32_t>* dist2 = nullptr);

}  // namespace voxshell
