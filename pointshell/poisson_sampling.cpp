#include "pointshell/poisson_sampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pointshell/point_grid.h"

namespace voxshell {

double poisson_spacing(double area, double count) {
  return 2.0 * std::sqrt(area / (2.0 * std::sqrt(3.0) * count));
}

namespace {

// The elimination's weight of a neighbour at distance d, (1 - d / d_max)^8 (poisson_sampling.h): d_min limits
// the weight of pairs closer than the sample count makes likely.
struct Weight {
  double d_min, d_max;
  double operator()(double d) const {
    const double x = 1 - std::max(d, d_min) / d_max;
    const double x2 = x * x, x4 = x2 * x2;
    return x4 * x4;
  }
};

// m candidates uniform by area: a triangle by its area (cumulative table cdf), then a uniform point in it; in
// chunks with their own generators (seeded from the seed and the chunk), so that the result does not depend
// on the number of threads.
std::vector<SurfaceSample> candidates(const TriangleMesh& mesh, const std::vector<double>& cdf, double area,
                                      size_t m, uint64_t seed) {
  std::vector<SurfaceSample> cand(m);
  constexpr size_t kChunk = 1 << 14;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, (m + kChunk - 1) / kChunk, 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t chunk = r.begin(); chunk != r.end(); ++chunk) {
          std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + chunk);
          std::uniform_real_distribution<double> u(0, 1);
          for (size_t i = chunk * kChunk; i < std::min(m, (chunk + 1) * kChunk); ++i) {
            const double target = u(rng) * area;
            const uint32_t t = uint32_t(std::min<size_t>(
                cdf.size() - 1, size_t(std::lower_bound(cdf.begin(), cdf.end(), target) - cdf.begin())));
            double r1 = u(rng), r2 = u(rng);
            if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
            const auto& f = mesh.triangles[t];
            const Vec3 a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
            cand[i] = {a + (b - a) * r1 + (c - a) * r2, t};
          }
        }
      });
  return cand;
}

// The candidates in Morton order of their cells of edge `cell`, so that neighbours have nearby indices and
// the elimination's scattered updates stay in cache.
void morton_order(std::vector<SurfaceSample>& cand, double cell) {
  const size_t m = cand.size();
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
  for (const auto& c : cand) lo = vmin(lo, c.p);
  auto spread = [](uint64_t v) {  // 21 bits to every third of 63
    v &= 0x1FFFFF;
    v = (v | v << 32) & 0x1F00000000FFFFull;
    v = (v | v << 16) & 0x1F0000FF0000FFull;
    v = (v | v << 8) & 0x100F00F00F00F00Full;
    v = (v | v << 4) & 0x10C30C30C30C30C3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
  };
  std::vector<std::pair<uint64_t, uint32_t>> key(m);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3 q = (cand[i].p - lo) / cell;
      key[i] = {spread(uint64_t(q.x)) | spread(uint64_t(q.y)) << 1 | spread(uint64_t(q.z)) << 2, uint32_t(i)};
    }
  });
  std::sort(key.begin(), key.end());
  std::vector<SurfaceSample> sorted(m);
  for (size_t k = 0; k < m; ++k) sorted[k] = cand[key[k].second];
  cand.swap(sorted);
}

// Every candidate's neighbours within d_max and its summed weight, through a grid of d_max cells: the lists
// in one flat array (candidate i's are near[start[i] .. start[i + 1])), found in parallel per chunk of
// candidates into the chunk's buffer, then placed in candidate order.
struct Neighbours {
  std::vector<uint32_t> start;
  std::vector<std::pair<uint32_t, float>> near;
  std::vector<double> w;
};
Neighbours neighbours(const std::vector<SurfaceSample>& cand, const Weight& weight, Progress& progress) {
  const size_t m = cand.size();
  std::vector<Vec3> pos(m);
  for (size_t i = 0; i < m; ++i) pos[i] = cand[i].p;
  const PointGrid grid(pos, weight.d_max);
  constexpr size_t kNearChunk = 4096;
  const size_t chunks = (m + kNearChunk - 1) / kNearChunk;
  std::vector<std::vector<std::pair<uint32_t, float>>> found(chunks);
  Neighbours n;
  n.start.assign(m + 1, 0);
  n.w.assign(m, 0.0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t chunk = r.begin(); chunk != r.end(); ++chunk) {
      auto& buf = found[chunk];
      const size_t end = std::min(m, (chunk + 1) * kNearChunk);
      for (size_t i = chunk * kNearChunk; i < end; ++i) {
        const size_t before = buf.size();
        double wi = 0;
        grid.for_each_within(pos[i], weight.d_max, [&](uint32_t j, double d2) {
          if (j == i) return;
          const float d = float(std::sqrt(d2));
          buf.emplace_back(j, d);
          wi += weight(d);
        });
        n.w[i] = wi;
        n.start[i + 1] = uint32_t(buf.size() - before);
      }
      progress.advance(end - chunk * kNearChunk);
    }
  });
  for (size_t i = 0; i < m; ++i) n.start[i + 1] += n.start[i];
  n.near.resize(n.start[m]);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t chunk = r.begin(); chunk != r.end(); ++chunk) {
      std::copy(found[chunk].begin(), found[chunk].end(), n.near.begin() + n.start[chunk * kNearChunk]);
      found[chunk] = {};
    }
  });
  return n;
}

// Elimination down to `count`, most crowded first, through a bucket queue: weights quantized to 2^16 levels,
// each level an intrusive list, so that a weight's fall is an O(1) move between lists and finding the most
// crowded candidate is a scan down from the last level used (weights only fall). Candidates within one level
// (1/65536 of the largest weight apart) go in a fixed order: the result is deterministic. Returns the
// removed flags.
std::vector<uint8_t> eliminate(Neighbours& n, const Weight& weight, size_t count) {
  const size_t m = n.w.size();
  std::vector<double>& w = n.w;
  constexpr uint32_t kLevels = 1u << 16;
  constexpr uint32_t kNil = 0xFFFFFFFFu;
  double w_top = 0;
  for (double x : w) w_top = std::max(w_top, x);
  const double scale = w_top > 0 ? (kLevels - 1) / w_top : 0;
  auto level = [&](double x) { return uint32_t(std::clamp(x * scale, 0.0, double(kLevels - 1))); };
  std::vector<uint32_t> head(kLevels, kNil), next(m, kNil), prev(m, kNil), lev(m);
  auto link = [&](uint32_t i, uint32_t l) {
    lev[i] = l;
    prev[i] = kNil;
    next[i] = head[l];
    if (head[l] != kNil) prev[head[l]] = i;
    head[l] = i;
  };
  auto unlink = [&](uint32_t i) {
    if (prev[i] != kNil)
      next[prev[i]] = next[i];
    else
      head[lev[i]] = next[i];
    if (next[i] != kNil) prev[next[i]] = prev[i];
  };
  for (uint32_t i = uint32_t(m); i-- > 0;) link(i, level(w[i]));
  std::vector<uint8_t> removed(m, 0);
  uint32_t top = kLevels - 1;
  for (size_t remaining = m; remaining > count; --remaining) {
    while (head[top] == kNil) --top;
    const uint32_t i = head[top];
    unlink(i);
    removed[i] = 1;
    for (uint32_t k = n.start[i]; k < n.start[i + 1]; ++k) {
      const auto [j, d] = n.near[k];
      if (removed[j]) continue;
      w[j] -= weight(d);
      const uint32_t l = level(w[j]);
      if (l != lev[j]) {
        unlink(j);
        link(j, l);
      }
    }
  }
  return removed;
}

}  // namespace

StatusOr<std::vector<SurfaceSample>> poisson_samples(const TriangleMesh& mesh, size_t count, uint64_t seed,
                                                     Progress& progress) {
  std::vector<double> cdf(mesh.triangles.size());
  double area = 0;
  for (size_t t = 0; t < cdf.size(); ++t) {
    const auto& f = mesh.triangles[t];
    area += 0.5 *
            norm(cross(mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]]));
    cdf[t] = area;
  }
  if (!(area > 0)) return Status{Code::kInvalidInput, "the mesh has no area to sample"};
  if (count == 0) return Status{Code::kInvalidInput, "no points requested", "points"};
  const size_t m = std::max<size_t>(5 * count, count + 1);
  if (m > (size_t(1) << 31)) return Status{Code::kTooLarge, "too many points requested", "points"};
  std::vector<SurfaceSample> cand = candidates(mesh, cdf, area, m, seed);
  if (count >= m) return cand;
  const double d_max = poisson_spacing(area, double(count));
  const Weight weight{d_max * (1 - std::pow(double(count) / double(m), 1.5)) * 0.65, d_max};
  morton_order(cand, d_max);
  progress.stage("sample elimination", m);
  Neighbours n = neighbours(cand, weight, progress);
  if (progress.cancelled()) return Status{Code::kCancelled, "cancelled while sampling"};
  const std::vector<uint8_t> removed = eliminate(n, weight, count);
  std::vector<SurfaceSample> out;
  out.reserve(count);
  for (uint32_t i = 0; i < m; ++i)
    if (!removed[i]) out.push_back(cand[i]);
  return out;
}

}  // namespace voxshell
