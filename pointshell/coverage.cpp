#include "pointshell/coverage.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <unordered_map>

#include "pointshell/point_grid.h"

namespace voxshell {
namespace {

// Probes of triangle t: barycentric lattice points (i/m, j/m), i + j <= m.
template <class Fn>
void for_each_probe(const TriangleMesh& mesh, size_t t, double delta, Fn&& fn) {
  const auto& f = mesh.triangles[t];
  const Vec3 a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
  const double longest = std::sqrt(std::max({norm2(b - a), norm2(c - b), norm2(a - c)}));
  // The caller bounds the point count, and with it the probe count; the cap only keeps the arithmetic finite.
  const int64_t m =
      std::clamp<int64_t>(int64_t(std::ceil(longest / (std::sqrt(3.0) * delta))), 1, int64_t(1) << 24);
  const double inv = 1.0 / double(m);
  for (int64_t i = 0; i <= m; ++i) {
    const Vec3 row = a + (b - a) * (double(i) * inv);
    for (int64_t j = 0, jmax = m - i; j <= jmax; ++j) fn(row + (c - a) * (double(j) * inv));
  }
}

// Shell points added during the fill, looked up by cell.
class AddedPoints {
 public:
  explicit AddedPoints(double cell) : inv_(1.0 / cell) {}
  void add(Vec3 p) { cells_[key(p)].push_back(p); }
  double nearest2_within(Vec3 p) const {
    double best = HUGE_VAL;
    const int64_t cx = c1(p.x), cy = c1(p.y), cz = c1(p.z);
    for (int64_t z = cz - 1; z <= cz + 1; ++z)
      for (int64_t y = cy - 1; y <= cy + 1; ++y)
        for (int64_t x = cx - 1; x <= cx + 1; ++x) {
          auto it = cells_.find(pack(x, y, z));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second) best = std::min(best, norm2(q - p));
        }
    return best;
  }

 private:
  int64_t c1(double v) const { return int64_t(std::floor(v * inv_)); }
  static uint64_t pack(int64_t x, int64_t y, int64_t z) {
    auto b = [](int64_t v) { return uint64_t(v + (int64_t(1) << 20)) & 0x1FFFFF; };
    return b(x) | b(y) << 21 | b(z) << 42;
  }
  uint64_t key(Vec3 p) const { return pack(c1(p.x), c1(p.y), c1(p.z)); }
  double inv_;
  std::unordered_map<uint64_t, std::vector<Vec3>> cells_;
};

}  // namespace

CoverageReport ensure_coverage(const TriangleMesh& mesh, double spacing, std::vector<SurfaceSample>& samples,
                               Progress& progress) {
  CoverageReport rep;
  const double delta = spacing / 4;
  const double reach = spacing - delta;  // a probe within this of a shell point is covered
  rep.probe_radius = delta;
  std::vector<Vec3> pos(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) pos[i] = samples[i].p;
  const PointGrid grid(pos, spacing);

  // Parallel pass: the largest covered gap, and the triangles that hold an uncovered probe.
  struct Local {
    double gap = 0;
    size_t probes = 0;
    std::vector<uint32_t> gaps;
  };
  tbb::enumerable_thread_specific<Local> locals;
  const size_t nt = mesh.triangles.size();
  progress.stage("coverage", nt);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 256), [&](const tbb::blocked_range<size_t>& r) {
    Local& l = locals.local();
    for (size_t t = r.begin(); t != r.end(); ++t) {
      bool uncovered = false;
      for_each_probe(mesh, t, delta, [&](Vec3 q) {
        ++l.probes;
        const double d2 = grid.nearest2_within(q, reach);
        if (d2 > reach * reach)
          uncovered = true;
        else
          l.gap = std::max(l.gap, d2);
      });
      if (uncovered) l.gaps.push_back(uint32_t(t));
    }
    progress.advance(r.size());
  });
  std::vector<uint32_t> gap_triangles;
  double gap2 = 0;
  for (auto& l : locals) {
    rep.probes += l.probes;
    gap2 = std::max(gap2, l.gap);
    gap_triangles.insert(gap_triangles.end(), l.gaps.begin(), l.gaps.end());
  }
  // Sequential fill, in triangle order: an uncovered probe becomes a point.
  std::sort(gap_triangles.begin(), gap_triangles.end());
  AddedPoints added(spacing);
  for (uint32_t t : gap_triangles)
    for_each_probe(mesh, t, delta, [&](Vec3 q) {
      const double d2 = std::min(grid.nearest2_within(q, reach), added.nearest2_within(q));
      if (d2 <= reach * reach) {
        gap2 = std::max(gap2, d2);
        return;
      }
      added.add(q);
      samples.push_back({q, t});
      ++rep.added;
    });
  rep.probe_gap = std::sqrt(gap2);
  rep.bound = rep.probe_gap + delta;
  return rep;
}

}  // namespace voxshell
