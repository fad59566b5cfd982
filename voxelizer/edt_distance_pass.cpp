#include "voxelizer/edt_distance_pass.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "core/task_group.h"
#include "runtime/src/simd_dispatch.h"
#include "voxelizer/euclidean_distance_transform.h"
#include "voxelizer/triangle_frame_batch.h"

namespace voxshell {
namespace {

// The EDT's caps from the states: none inside (kEdtInf), far2 in the exterior band, and surface voxels need
// no seed.
VOXSHELL_WIDE_CLONES
void edt_caps(const uint8_t* __restrict st, size_t n, int64_t far2, int64_t* __restrict caps) {
  for (size_t i = 0; i < n; ++i) caps[i] = st[i] == kOpen ? kEdtInf : (st[i] == kExterior ? far2 : 0);
}

// The largest squared distance from an interior voxel to the nearest surface voxel of its own row (kEdtInf if
// a row holds interior voxels but no surface voxel): a bound on every interior voxel's distance to its
// nearest seed, which caps the EDT. spans: each row's voxels that may be interior. flood: the interior is
// what a flood fill from the grid's border did not reach, so the voxels between two neighbouring surface
// voxels of a row are all interior or all exterior (a run of them is face-connected), and none before a row's
// first surface voxel or after its last is interior: one state a gap then tells the gap's depth.
int64_t interior_row_bound2(const GridSpec& g, const VoxelStates& state, const std::vector<uint64_t>& seeds,
                            const std::vector<size_t>& row_start, const std::vector<RowSpan>& spans,
                            bool flood) {
  const size_t rows = size_t(g.ny) * g.nz;
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rows, 64), int64_t(0),
      [&](const tbb::blocked_range<size_t>& r, int64_t best) {
        if (flood) {
          for (size_t row = r.begin(); row != r.end(); ++row)
            for (size_t s = row_start[row] + 1; s < row_start[row + 1]; ++s) {
              const int64_t gap = int64_t(seeds[s] - seeds[s - 1]);
              if (gap > 1 && state[seeds[s - 1] + 1] == kOpen) best = std::max(best, (gap / 2) * (gap / 2));
            }
          return best;
        }
        for (size_t row = r.begin(); row != r.end(); ++row) {
          const int lo = std::max(spans[row].lo, 0), hi = std::min(spans[row].hi, int(g.nx));
          if (lo >= hi) continue;
          const uint8_t* st = state.data() + row * g.nx;
          const size_t s0 = row_start[row], s1 = row_start[row + 1];
          if (s0 == s1) {
            if (count_equal(st + lo, size_t(hi - lo), kOpen)) return kEdtInf;
            continue;
          }
          auto x_of = [&](size_t s) { return int64_t(seeds[s] - row * g.nx); };
          size_t s = s0;  // the first seed at or after i
          for (int64_t i = lo; i < hi; ++i) {
            while (s < s1 && x_of(s) < i) ++s;
            if (st[i] != kOpen) continue;
            int64_t d = kEdtInf;
            if (s < s1) d = x_of(s) - i;
            if (s > s0) d = std::min(d, i - x_of(s - 1));
            best = std::max(best, d * d);
          }
        }
        return best;
      },
      [](int64_t a, int64_t b) { return std::max(a, b); });
}

// The seeds' triangles prepared once each (TriangleFrame), numbered in the order the seeds (in grid order)
// first meet them, so that the voxels of nearby rows find their frames near each other in memory.
struct SeedFrames {
  std::vector<uint32_t> of_seed;  // per seed: its frame
  std::unique_ptr<TriangleFrame[]> frames;

  void build(const SurfaceSeeds& seeds, const std::vector<Triangle>& prims) {
    constexpr uint32_t kNoFrame = 0xFFFFFFFFu;
    std::vector<uint32_t> frame_of(prims.size(), kNoFrame), frame_tri;
    of_seed.resize(seeds.size());
    for (size_t s = 0; s < seeds.size(); ++s) {
      uint32_t& f = frame_of[seeds.triangle[s]];
      if (f == kNoFrame) f = uint32_t(frame_tri.size()), frame_tri.push_back(seeds.triangle[s]);
      of_seed[s] = f;
    }
    // Uninitialised, so that the threads that fill the frames are the first to touch their pages.
    frames.reset(new TriangleFrame[frame_tri.size()]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frame_tri.size(), 1024),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t f = r.begin(); f != r.end(); ++f) {
                          const Triangle& t = prims[frame_tri[f]];
                          frames[f] = triangle_frame(t.a, t.b, t.c, t.degenerate);
                        }
                      });
  }
};

// The values of one row the transform handed over, voxels [lo, hi) of it: a surface voxel 0 (its seed's
// value is stored afterwards), a voxel with no seed within its cap the clamp, and every other the distance to
// its nearest seed's triangle, 64 at a time (the triangles fetched ahead of the arithmetic, the square roots
// taken together), signed and clamped.
void row_values(const EdtRow& r, uint32_t lo, uint32_t hi, const uint8_t* st, const uint32_t* nearest,
                const int64_t* dist2, int64_t far2, const SeedFrames& frames, SignedClamp clamp,
                float* row_vals) {
  constexpr uint32_t kBatch = 64;
  uint32_t at[kBatch];
  const TriangleFrame* tri[kBatch];
  double d2[kBatch];
  uint32_t m = 0;
  auto flush = [&] {
    frame_dist2_batch(tri, at, r.j + 0.5, r.k + 0.5, m, d2);
    for (uint32_t c = 0; c < m; ++c) row_vals[at[c]] = clamp(float(std::sqrt(d2[c])), st[at[c]] == kOpen);
    m = 0;
  };
  for (uint32_t i = lo; i < hi; ++i) {
    const uint32_t s = nearest[i - r.lo];
    if (st[i] == kSurface) {
      row_vals[i] = 0;
    } else if (s == kNoSeed || (st[i] == kExterior && dist2[i - r.lo] > far2)) {
      row_vals[i] = clamp(HUGE_VALF, st[i] == kOpen);
    } else {
      // Distance to the nearest seed's closest triangle: a true distance to the surface, so never below
      // exact, and exact wherever the voxel shares that triangle with its nearest surface voxel.
      at[m] = i;
      tri[m] = &frames.frames[frames.of_seed[s]];
      __builtin_prefetch(tri[m]);
      __builtin_prefetch(reinterpret_cast<const char*>(tri[m]) + 64);
      if (++m == kBatch) flush();
    }
  }
  if (m) flush();
}

}  // namespace

Status edt_distance_pass(const DistancePassInput& in, const SurfaceSeeds& seeds, DistancePassOutput& out,
                         StageTimer& clock) {
  const GridSpec& g = in.grid;
  VoxelStates& state = out.state;
  float* vals = out.values.data();
  if (seeds.size() >= 0xFFFFFFFEu)
    return Status{Code::kTooLarge,
                  "the grid has " + std::to_string(seeds.size()) +
                      " surface voxels; method edt handles fewer than 2^32 - 2: use method chamfer5 or a "
                      "larger voxel_size",
                  "method"};
  // An exterior voxel whose nearest surface voxel center is more than band_out + sqrt(3)/2 away is beyond the
  // band (the surface point lies within sqrt(3)/2 of that center), so only voxels within Chebyshev distance
  // sqrt(far2) of the solid need a value, and exterior ones farther than far2 from their nearest surface
  // voxel need no triangle distance. The transform reads no neighbours: its spans need no margin.
  const double band_out = in.clamp.band_out;
  const double far2 = (band_out + 0.8661) * (band_out + 0.8661);
  const int64_t far2_int = int64_t(std::floor(far2));  // squared voxel distances are integers
  int edt_reach = 0;
  while (int64_t(edt_reach + 1) * (edt_reach + 1) <= far2_int) ++edt_reach;
  const std::vector<RowSpan> spans = solid_row_spans(g, state, edt_reach, in.solid);
  // The cap: interior voxels need their nearest seed whatever its distance, exterior ones only within far2.
  const int64_t cap2 = std::max(
      far2_int, interior_row_bound2(g, state, seeds.voxels, seeds.row_start, spans, in.flood_interior));
  // Only the last pass needs the frames: they are made (the numbering serially) alongside the first two.
  SeedFrames frames;
  WaitingTaskGroup framing;
  framing.run([&] { frames.build(seeds, in.prims); });
  // The transform's region: in flood mode the spans, which hold the solid and the band (see
  // edt_nearest_seed()); the words outside keep the far exterior value. A winding-number solid can meet the
  // exterior without a surface voxel between them (at a hole), so there it runs over the whole grid.
  const std::vector<RowSpan>* region = in.solid ? &spans : nullptr;
  const float far_exterior = in.clamp.far_exterior();
  // The voxels of a row the transform hands over that need a value: those in the spans (the same in flood
  // mode; in winding mode the transform runs over whole rows).
  auto needed = [&](const EdtRow& r) {
    const size_t row = r.j + size_t(r.k) * g.ny;
    const int lo = std::max(spans[row].lo, int(r.lo)), hi = std::max(std::min(spans[row].hi, int(r.hi)), lo);
    return std::pair<uint32_t, uint32_t>(uint32_t(lo), uint32_t(hi));
  };
  // The rows' classes are taken as each row is finished (while its states are in cache), counted per thread.
  tbb::combinable<std::array<uint64_t, 3>> class_counts([] { return std::array<uint64_t, 3>{0, 0, 0}; });
  EdtLastPass last;
  last.ready = [&] { framing.wait(); };
  // Each voxel's cap (edt_caps()); none for the voxels outside the spans.
  last.caps = [&](const EdtRow& r, int64_t* caps) {
    const uint8_t* st = state.data() + (r.j + size_t(r.k) * g.ny) * g.nx;
    const auto [lo, hi] = needed(r);
    std::fill(caps, caps + (lo - r.lo), int64_t(0));
    std::fill(caps + (hi - r.lo), caps + (r.hi - r.lo), int64_t(0));
    edt_caps(st + lo, hi - lo, far2_int, caps + (lo - r.lo));
  };
  last.finish = [&](const EdtRow& r, const uint32_t* nearest, const int64_t* dist2) {
    const size_t row = r.j + size_t(r.k) * g.ny;
    uint8_t* st = state.data() + row * g.nx;
    float* row_vals = vals + row * g.nx;
    const auto [lo, hi] = needed(r);
    if (!region) {  // else the transform left the words outside the spans as they were
      std::fill(row_vals, row_vals + lo, far_exterior);
      std::fill(row_vals + hi, row_vals + g.nx, far_exterior);
    }
    row_values(r, lo, hi, st, nearest, dist2, far2_int, frames, in.clamp, row_vals);
    classify_row(st, g.nx, spans[row], class_counts.local().data());
  };
  edt_nearest_seed(g, seeds.voxels, seeds.row_start, cap2, reinterpret_cast<AliasU32*>(vals), last, region);
  // The rows the transform did not hand over (flood mode, no voxel in the span): exterior, and already the
  // far exterior value.
  const size_t rows = size_t(g.ny) * g.nz;
  if (region)
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 256), [&](const tbb::blocked_range<size_t>& r) {
      uint64_t* local = class_counts.local().data();
      for (size_t row = r.begin(); row != r.end(); ++row)
        if (spans[row].lo >= spans[row].hi) classify_row(state.data() + row * g.nx, g.nx, spans[row], local);
    });
  class_counts.combine_each([&](const std::array<uint64_t, 3>& c) {
    for (int q = 0; q < 3; ++q) out.counts[q] += c[q];
  });
  clock.lap("edt");
  store_seeds(seeds, in.clamp, vals);
  clock.lap("signs");
  return Status::Ok();
}

}  // namespace voxshell
