#include "voxelizer/scan_convert.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

#include "voxelizer/triangle_box_overlap.h"
#include "voxelizer/voxel_state.h"

namespace voxshell {
namespace {

struct Range {
  int lo[3], hi[3];  // inclusive voxel index ranges
};

template <class Emit>
void descend(const Triangle& t, const TriangleVoxelTest& test, const Range& r, Emit& emit) {
  const int64_t volume = int64_t(r.hi[0] - r.lo[0] + 1) * (r.hi[1] - r.lo[1] + 1) * (r.hi[2] - r.lo[2] + 1);
  if (volume <= 64) {
    // Small ranges (most triangles of a fine mesh, whole): every voxel with the per-voxel test.
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        test.row(j, k, r.lo[0], r.hi[0], [&](int i) { emit(i, j, k); });
    return;
  }
  const Vec3 lo{double(r.lo[0]), double(r.lo[1]), double(r.lo[2])};
  const Vec3 hi{double(r.hi[0] + 1), double(r.hi[1] + 1), double(r.hi[2] + 1)};
  if (!triangle_box_overlap((lo + hi) * 0.5, (hi - lo) * 0.5, t.a, t.b, t.c)) return;
  int axis = 0, span = r.hi[0] - r.lo[0];
  for (int a = 1; a < 3; ++a)
    if (r.hi[a] - r.lo[a] > span) {
      span = r.hi[a] - r.lo[a];
      axis = a;
    }
  if (span == 0) {
    emit(r.lo[0], r.lo[1], r.lo[2]);
    return;
  }
  const int mid = r.lo[axis] + span / 2;
  Range left = r, right = r;
  left.hi[axis] = mid;
  right.lo[axis] = mid + 1;
  descend(t, test, left, emit);
  descend(t, test, right, emit);
}

}  // namespace

Status scan_convert(const GridSpec& grid, const std::vector<Triangle>& tris, VoxelStates& state,
                    std::vector<SurfaceHit>* hits, Progress& progress) {
  const int dims[3] = {int(grid.nx), int(grid.ny), int(grid.nz)};
  tbb::enumerable_thread_specific<std::vector<SurfaceHit>> local_hits;
  progress.stage("scan conversion", tris.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 256),
                    [&](const tbb::blocked_range<size_t>& br) {
                      std::vector<SurfaceHit>* out = hits ? &local_hits.local() : nullptr;
                      for (size_t ti = br.begin(); ti != br.end(); ++ti) {
                        const Triangle& t = tris[ti];
                        const Vec3 lo = vmin(t.a, vmin(t.b, t.c)), hi = vmax(t.a, vmax(t.b, t.c));
                        Range r;
                        bool empty = false;
                        for (int a = 0; a < 3; ++a) {
                          // Closed voxel boxes [i, i+1] that meet [lo, hi]: i in [ceil(lo) - 1, floor(hi)].
                          r.lo[a] = std::max(0, int(std::ceil(lo[a])) - 1);
                          r.hi[a] = std::min(dims[a] - 1, int(std::floor(hi[a])));
                          if (r.lo[a] > r.hi[a]) empty = true;
                        }
                        if (empty) continue;
                        auto emit = [&](int i, int j, int k) {
                          const uint64_t v = grid.index(uint32_t(i), uint32_t(j), uint32_t(k));
                          std::atomic_ref<uint8_t>(state[v]).store(kSurface, std::memory_order_relaxed);
                          if (out) out->push_back({uint32_t(ti), v});
                        };
                        descend(t, TriangleVoxelTest(t.a, t.b, t.c), r, emit);
                      }
                      progress.advance(br.size());
                    });
  if (progress.cancelled()) return {Code::kCancelled, "cancelled during scan conversion"};
  if (hits) {
    hits->clear();
    for (auto& h : local_hits) hits->insert(hits->end(), h.begin(), h.end());
  }
  return Status::Ok();
}

}  // namespace voxshell
