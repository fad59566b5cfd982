#include "voxelizer/inside_outside.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <vector>

namespace voxshell {
namespace {

// The flood fill against the winding number at about 4,000 voxels spread over the grid.
void check_leaks(const GridSpec& g, const FastWindingNumber& w, const VoxelStates& state,
                 VoxelizeReport& rep) {
  const size_t n = g.count();
  const size_t stride = std::max<size_t>(1, n / 4000);
  std::vector<size_t> sample;
  for (size_t v = stride / 2; v < n; v += stride)
    if (state[v] != kSurface) sample.push_back(v);
  std::atomic<uint64_t> mismatches{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, sample.size(), 64),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t s = r.begin(); s != r.end(); ++s) {
                        const size_t v = sample[s];
                        const double wn = w(g.corner_local(v) + Vec3{0.5, 0.5, 0.5});
                        const bool flood_inside = state[v] == kOpen;
                        // Margins of 0.1 around 1/2 absorb the fast winding number's far-field error; across
                        // large holes the interior of a shape has w of only 0.7 to 0.9.
                        if ((flood_inside && wn < 0.4) || (!flood_inside && wn > 0.6))
                          mismatches.fetch_add(1);
                      }
                    });
  rep.leak_samples = sample.size();
  rep.leak_mismatches = mismatches.load();
  if (rep.leak_mismatches > std::max<uint64_t>(2, rep.leak_samples / 500)) {
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "the exterior flood fill disagrees with the winding number on %.1f%% of %llu sampled voxels: "
        "the surface has holes or is not closed; sign by the winding number instead",
        100.0 * double(rep.leak_mismatches) / double(rep.leak_samples), (unsigned long long)rep.leak_samples);
    rep.warnings.push_back({WarningCode::kFloodFillLeak, rep.leak_mismatches, rep.leak_samples, buf});
  }
}

}  // namespace

Status classify_inside_outside(const GridSpec& g, SignMode sign, const FastWindingNumber* winding,
                               VoxelStates& state, VoxelizeReport& rep, Progress& progress,
                               StageTimer& clock) {
  if (sign == SignMode::kFlood) {
    if (!winding) {
      rep.leak_check_skipped = true;
      return Status::Ok();
    }
    check_leaks(g, *winding, state, rep);
    clock.lap("leak check");
    return Status::Ok();
  }
  const FastWindingNumber& w = *winding;
  progress.stage("winding numbers", g.nz);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, g.nz), [&](const tbb::blocked_range<uint32_t>& r) {
    for (uint32_t k = r.begin(); k != r.end(); ++k) {
      for (uint32_t j = 0; j < g.ny; ++j)
        for (uint32_t i = 0; i < g.nx; ++i) {
          const size_t v = g.index(i, j, k);
          if (state[v] == kSurface) continue;
          state[v] = w(Vec3{i + 0.5, j + 0.5, k + 0.5}) >= 0.5 ? kOpen : kExterior;
        }
      if (!progress.advance(1)) return;
    }
  });
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled during the winding-number pass"};
  clock.lap("winding numbers");
  return Status::Ok();
}

}  // namespace voxshell
