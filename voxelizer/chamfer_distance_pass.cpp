#include "voxelizer/chamfer_distance_pass.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "runtime/src/simd_dispatch.h"
#include "voxelizer/chamfer_distance.h"

namespace voxshell {
namespace {

// Unsigned voxel distances to signed, clamped mesh units (SignedClamp), for the voxels of a stretch that are
// not surface voxels. Both signs are computed and one is kept, so that the loop vectorises.
VOXSHELL_WIDE_CLONES
void sign_stretch(float* __restrict v, const uint8_t* __restrict st, size_t n, SignedClamp clamp) {
  for (size_t i = 0; i < n; ++i) {
    const double d = v[i];
    const float in = clamp.inside(d), out = clamp.outside(d);
    v[i] = st[i] == kSurface ? v[i] : st[i] == kOpen ? in : out;
  }
}

}  // namespace

Status chamfer_distance_pass(const DistancePassInput& in, const SurfaceSeeds& seeds, ChamferMask mask,
                             DistancePassOutput& out, StageTimer& clock) {
  const GridSpec& g = in.grid;
  float* values = out.values.data();
  const size_t rows = size_t(g.ny) * g.nz;
  // The region that needs values: every row's stretch within Chebyshev distance band_out + 2 of the solid. A
  // chamfer value within the exterior band comes from a path that stays within band_out of its seed, so the
  // band is as if the whole grid were swept; the rest of the exterior is clamped to -band_out anyway. The
  // propagation reads up to two voxels beyond a row's span, in the rows up to two away: `reach` is that
  // neighbourhood. Values start unknown (infinite) in the reach and at the far exterior value elsewhere, so
  // that each voxel outside the reach is written once.
  const std::vector<RowSpan> spans =
      solid_row_spans(g, out.state, int(std::ceil(in.clamp.band_out)) + 2, in.solid);
  constexpr int kReadReach = 2;  // the 5x5x5 mask's reach
  const std::vector<RowSpan> reach = grow_row_spans(g, spans, kReadReach);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      float* v = values + row * g.nx;
      std::fill(v + reach[row].lo, v + reach[row].hi, HUGE_VALF);
    }
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, seeds.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t s = r.begin(); s != r.end(); ++s)
                        values[seeds.voxels[s]] = seeds.distance[s];
                    });
  chamfer_propagate(g, values, mask, &spans);
  clock.lap("chamfer");
  // Unsigned voxel distances to signed, clamped mesh units; in the reach beyond the spans, the far exterior
  // value. The voxel classes, row by row alongside.
  const float far_exterior = in.clamp.far_exterior();
  std::atomic<uint64_t> counts[3] = {0, 0, 0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 16), [&](const tbb::blocked_range<size_t>& r) {
    uint64_t local[3] = {0, 0, 0};
    for (size_t row = r.begin(); row != r.end(); ++row) {
      const size_t base = row * g.nx;
      const int lo = std::max(spans[row].lo, reach[row].lo),
                hi = std::max(std::min(spans[row].hi, reach[row].hi), lo);
      float* v = values + base;
      std::fill(v + reach[row].lo, v + lo, far_exterior);
      sign_stretch(v + lo, out.state.data() + base + size_t(lo), size_t(hi - lo), in.clamp);
      std::fill(v + hi, v + std::max(hi, reach[row].hi), far_exterior);
      classify_row(out.state.data() + base, g.nx, spans[row], local);
    }
    for (int q = 0; q < 3; ++q) counts[q].fetch_add(local[q], std::memory_order_relaxed);
  });
  for (int q = 0; q < 3; ++q) out.counts[q] += counts[q].load();
  store_seeds(seeds, in.clamp, values);
  clock.lap("signs");
  return Status::Ok();
}

}  // namespace voxshell
