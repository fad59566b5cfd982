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

// The last pass (along z) hands the caller blocks of neighbouring lines, (i, j) for i in [i0, i1) (at most
// kEdtBlock), over voxels k in [k0, k1) (the lines' voxels in the region lie within); a block's arrays hold line
// i's voxel k at at(i, k). Blocks without a region voxel are skipped; both callbacks are called concurrently for
// different blocks.
constexpr uint32_t kEdtBlock = 64;
constexpr int64_t kEdtInf = INT64_MAX;
struct EdtBlock {
  uint32_t j, i0, i1, k0, k1;
  size_t at(uint32_t i, uint32_t k) const { return size_t(i - i0) * (k1 - k0) + (k - k0); }
};
struct EdtLastPass {
  // caps[i - i0]: the squared distance beyond which no voxel of line i needs its nearest seed, given partial2:
  // each voxel's squared distance to the nearest seed in its z-plane (an upper bound of the whole; kEdtInf if
  // none, or outside the region).
  std::function<void(const EdtBlock& block, const int64_t* partial2, int64_t* caps)> cap2;
  // nearest: each voxel's nearest seed (exact within its line's cap; beyond it any farther seed, or kNoSeed;
  // kNoSeed outside the region), dist2 the squared voxel distance to it. It may overwrite the block's words in
  // `ids` within the region.
  std::function<void(const EdtBlock& block, const uint32_t* nearest, const int64_t* dist2)> finish;
};

// seeds: the seeds' voxel indices, ascending, fewer than 2^32 - 2; row_start[row] .. row_start[row + 1]: the
// seeds of row j + k * ny (so a seed's id is its position in `seeds`). ids: grid.count() words of scratch. Ties
// are broken toward the lower coordinate along the pass, deterministically.
// cap2: the squared distance beyond which no voxel needs its nearest seed. Partial distances above a cap are
// dropped (every partial distance on the way to a voxel's nearest seed is at most the whole, so a voxel within
// the cap gets exactly the seed it would get without one), which empties most lines of the far exterior.
// region (one span per row, holding every seed; nullptr: the whole grid): the voxels the transform computes; it
// neither reads nor writes the words outside. A voxel gets its nearest seed s exactly when the passes'
// intermediate voxels on the way to it lie in the region. They are s itself or voxels nearer to the voxel than s,
// and all lie within Chebyshev distance |voxel - s| of s. For a flood-filled solid, the solid and its exterior band
// are such a region: the voxels nearer to an interior voxel than its nearest surface voxel are interior (a
// face-adjacent path among them meets no surface voxel), and an exterior voxel within distance d of the surface
// voxels has its intermediates within Chebyshev distance d of them.
void edt_nearest_seed(const GridSpec& grid, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                      int64_t cap2, AliasU32* ids, const EdtLastPass& last,
                      const std::vector<RowSpan>* region = nullptr);

}  // namespace voxshell
