#include "voxelizer/exact_distance_pass.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "voxelizer/band_dilation.h"

namespace voxshell {
namespace {

// Up to eight distinct triangles found for the previous block: the next block's first guesses.
struct BlockHints {
  uint32_t tri[8];
  int count = 0;
  void add(uint32_t t) {
    for (int k = 0; k < count; ++k)
      if (tri[k] == t) return;
    if (count < 8) tri[count++] = t;
  }
};

// Calls fn(i0, j0, k0, hints) for every 4x2x2 block of voxels (the last ones cut by the grid) that meets the
// spans of its rows, in parallel over rows of blocks along x, each row in order so that hints carry from one
// block to the next.
template <class Fn>
void for_each_block(const GridSpec& g, const std::vector<RowSpan>& spans, Progress& progress, Fn&& fn) {
  const uint32_t by = (g.ny + 1) / 2, bz = (g.nz + 1) / 2;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(by) * bz, 2),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t row = r.begin(); row != r.end(); ++row) {
                        const uint32_t j0 = uint32_t(row % by) * 2, k0 = uint32_t(row / by) * 2;
                        int lo = int(g.nx), hi = 0;
                        for (uint32_t k = k0; k < std::min(k0 + 2, g.nz); ++k)
                          for (uint32_t j = j0; j < std::min(j0 + 2, g.ny); ++j) {
                            const RowSpan& sp = spans[j + size_t(k) * g.ny];
                            if (sp.lo < sp.hi) lo = std::min(lo, sp.lo), hi = std::max(hi, sp.hi);
                          }
                        BlockHints hints;
                        for (uint32_t i0 = uint32_t(lo) & ~3u; int(i0) < hi; i0 += 4) fn(i0, j0, k0, hints);
                        if (!progress.advance(1)) return;
                      }
                    });
}

}  // namespace

Status exact_distance_pass(const DistancePassInput& in, DistancePassOutput& out, Progress& progress,
                           StageTimer& clock) {
  const GridSpec& g = in.grid;
  const VoxelStates& state = out.state;
  float* values = out.values.data();
  const double band_out = in.clamp.band_out, in_clamp = in.clamp.in_clamp;
  // A voxel center within band_out of the surface has its closest surface point in some surface voxel, whose
  // center is within band_out + 1/2 in every coordinate: index offsets of at most floor(band_out + 1/2).
  const int reach = int(std::floor(band_out + 0.5));
  const GridVector<uint8_t> band = surface_band(g, state, reach);
  // Every voxel the blocks must see (surface, interior, band) is within the band's reach of a solid voxel.
  const std::vector<RowSpan> spans = solid_row_spans(g, state, reach + 1, in.solid);
  clock.lap("exterior band");
  progress.stage("exact distance", size_t((g.ny + 1) / 2) * ((g.nz + 1) / 2));
  for_each_block(g, spans, progress, [&](uint32_t i0, uint32_t j0, uint32_t k0, BlockHints& hints) {
    // Lanes 0-7 and 8-15 are 2x2x2 cubes side by side: the halves that a CPU without AVX-512 traverses apart.
    Vec3 p[16];
    double lim2[16];
    size_t idx[16];
    uint32_t active = 0;
    for (int l = 0; l < 16; ++l) {
      const uint32_t i = i0 + (l & 1) + 2 * (l >> 3), j = j0 + (l >> 1 & 1), k = k0 + (l >> 2 & 1);
      if (i >= g.nx || j >= g.ny || k >= g.nz) continue;
      const size_t v = g.index(i, j, k);
      const uint8_t st = state[v];
      if (st == kExterior && !band[v]) continue;
      const double lim = st == kSurface ? HUGE_VAL : (st == kExterior ? band_out : in_clamp);
      p[l] = Vec3{i + 0.5, j + 0.5, k + 0.5};
      lim2[l] = lim == HUGE_VAL ? HUGE_VAL : lim * lim;
      idx[l] = v;
      active |= 1u << l;
    }
    if (!active) return;
    TriangleBvh::Hit res[16];
    in.bvh->nearest_block(p, active, lim2, hints.tri, hints.count, res);
    hints.count = 0;
    for (int l = 0; l < 16; ++l) {
      if (!(active >> l & 1)) continue;
      const size_t v = idx[l];
      const uint8_t st = state[v];
      if (res[l].triangle == TriangleBvh::kNone) {
        values[v] = in.clamp(std::sqrt(lim2[l]), st != kExterior);
        continue;
      }
      hints.add(res[l].triangle);
      const bool inside = st == kOpen || (st == kSurface && in.signs.surface_inside(p[l], res[l], in.prims));
      values[v] = in.clamp(std::sqrt(res[l].dist2), inside);
    }
  });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the exact distance pass"};
  clock.lap("exact distance");
  classify_grid(out.state, out.counts);
  return Status::Ok();
}

}  // namespace voxshell
