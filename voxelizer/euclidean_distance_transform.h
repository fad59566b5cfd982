// Exact Euclidean distance transform with feature (nearest-seed) transform, in linear time by three separable
// passes (P. Felzenszwalb & D. Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing
// 8, 2012). Each voxel receives the seed voxel whose center is nearest to its own.
//
// The passes run along z, y, then x. The first is the 1D nearest seed of each z-line, two scans over whole
// rows; the second takes lower envelopes of parabolas along y over blocks of neighbouring columns of one
// z-plane; the last takes them along the rows themselves and hands each finished row to the caller, so that
// no pass moves lines between planes and the caller walks rows as the grids lie.
//
// The y and x passes find each voxel's minimum within a window of its own first (sixteen voxels at a time, as
// deep as the voxel lies: sixteen neighbouring voxels of a row in the y pass, whose window steps are rows of
// a block copied a row segment at a time; sixteen of one row in the x pass), and take the envelope only for a
// line where the window is not enough: linear time still, at a fraction of the envelope's cost where the
// solid is thin.
//
// Memory: one 32-bit word a voxel, the caller's (voxelize() lends it the buffer the distances go to, so that
// an EDT touches no more memory than a chamfer pass), holding the nearest seed's id between passes.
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

constexpr int64_t kEdtInf = INT64_MAX;

// The last pass (along x) hands the caller one row at a time: row j + k * ny over its region voxels [lo, hi);
// a row's arrays hold voxel i at [i - lo]. Rows without a region voxel are skipped; the callbacks are called
// concurrently for different rows.
struct EdtRow {
  uint32_t j, k, lo, hi;
};
struct EdtLastPass {
  // Called once, on the calling thread, before the first caps or finish (may be empty): the caller's moment
  // to wait for what it prepared alongside the first two passes.
  std::function<void()> ready;
  // caps[i - lo]: the squared distance beyond which voxel i does not need its nearest seed (at most the
  // global cap counts).
  std::function<void(const EdtRow& row, int64_t* caps)> caps;
  // nearest: each voxel's nearest seed (exact within its cap; beyond it any farther seed, or kNoSeed), dist2
  // the squared voxel distance to it (kEdtInf with kNoSeed). It may overwrite the row's words in `ids`.
  std::function<void(const EdtRow& row, const uint32_t* nearest, const int64_t* dist2)> finish;
};

// seeds: the seeds' voxel indices, ascending, fewer than 2^32 - 2; row_start[row] .. row_start[row + 1]: the
// seeds of row j + k * ny (so a seed's id is its position in `seeds`). ids: grid.count() words of scratch.
// Ties are broken toward the lower coordinate along each pass, deterministically. cap2: the squared distance
// beyond which no voxel needs its nearest seed. Partial distances above a cap are dropped (every partial
// distance on the way to a voxel's nearest seed is at most the whole, so a voxel within the cap gets exactly
// the seed it would get without one), which empties most lines of the far exterior. region (one span per row,
// holding every seed; nullptr: the whole grid): the voxels the transform computes; it neither reads nor
// writes the words outside. A voxel gets its nearest seed s exactly when the passes' intermediate voxels on
// the way to it lie in the region: (s.x, s.y, z) and (s.x, y, z) for the voxel (x, y, z). Both are nearer to
// the voxel than s, or s itself, and lie within Chebyshev distance |voxel - s| of s. For a flood-filled
// solid, the solid and its exterior band are such a region: the voxels nearer to an interior voxel than its
// nearest surface voxel are interior (a face-adjacent path among them meets no surface voxel), and an
// exterior voxel within distance d of the surface voxels has its intermediates within Chebyshev distance d of
// them.
void edt_nearest_seed(const GridSpec& grid, const std::vector<uint64_t>& seeds,
                      const std::vector<size_t>& row_start, int64_t cap2, AliasU32* ids,
                      const EdtLastPass& last, const std::vector<RowSpan>* region = nullptr);

}  // namespace voxshell
