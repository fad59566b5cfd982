// Exact Euclidean distance transform with feature (nearest-seed) transform, in linear time by three separable
// passes of lower envelopes of parabolas (P. Felzenszwalb & D. Huttenlocher, "Distance Transforms of Sampled
// Functions", Theory of Computing 8, 2012). Each voxel receives the seed voxel whose centre is nearest to its own.
//
// Memory: one 32-bit word a voxel, the caller's (voxelize() lends it the buffer the distances go to, so that an
// EDT touches no more memory than a chamfer pass). No squared-distance grid is kept: the parabola of a voxel is
// computed from its current seed's coordinates.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "voxelizer/grid.h"

namespace voxshell {

constexpr uint32_t kNoSeed = 0xFFFFFFFFu;

// A 32-bit word that may share storage with the float grid it is written over (GCC/Clang may_alias).
using AliasU32 = uint32_t __attribute__((may_alias));

// The last pass (along z) is driven by the caller, line by line: line (i, j) holds voxels (i, j, k), k in
// [0, nz), and its arrays are indexed by k. Both are called concurrently for different lines.
// cap2(i, j, partial2): the squared distance beyond which no voxel of the line needs its nearest seed, given each
// voxel's squared distance to the nearest seed in its z-plane (an upper bound of the whole; kEdtInf if none).
// finish(i, j, nearest, dist2): nearest[k] is the voxel's nearest seed (exact within the line's cap; beyond it
// any farther seed, or kNoSeed), dist2[k] the squared voxel distance to it. It may overwrite the line's words in
// `ids`.
constexpr int64_t kEdtInf = INT64_MAX;
struct EdtLastPass {
  std::function<int64_t(uint32_t i, uint32_t j, const int64_t* partial2)> cap2;
  std::function<void(uint32_t i, uint32_t j, const uint32_t* nearest, const int64_t* dist2)> finish;
};

// seeds: the seeds' voxel indices, ascending; row_start[row] .. row_start[row + 1]: the seeds of row j + k * ny
// (so a seed's id is its position in `seeds`). ids: grid.count() words of scratch, every one written. Ties are
// broken toward the lower coordinate along the pass, deterministically.
// cap2: the squared distance beyond which no voxel needs its nearest seed. Partial distances above a cap are
// dropped (every partial distance on the way to a voxel's nearest seed is at most the whole, so a voxel within
// the cap gets exactly the seed it would get without one), which empties most lines of the far exterior.
void edt_nearest_seed(const GridSpec& grid, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                      int64_t cap2, AliasU32* ids, const EdtLastPass& last);

}  // namespace voxshell
