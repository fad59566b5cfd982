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

// How triangle t is probed: the barycentric lattice (i/m, j/m), i + j <= m, m from the longest edge; or, for
// a sliver, where that lattice would take far more probes than the triangle's area needs, rows parallel to
// the longest edge ab (the foot of the altitude from c lies on ab, so each row's segment holds the projection
// of every point above it): K + 1 rows at most row_step apart, each sampled at most row_step apart with both
// ends. A point is then within hypot(row_step, row_step / 2) = delta of a probe of the row below it.
struct ProbePlan {
  Vec3 a, b, c;
  int64_t m = 0;     // > 0: the barycentric lattice
  int64_t rows = 0;  // > 0: K, the row lattice
  double step = 0;
  uint64_t count = 0;
};

ProbePlan plan_probes(const TriangleMesh& mesh, size_t t, double delta) {
  const auto& f = mesh.triangles[t];
  ProbePlan p;
  Vec3 v[3] = {mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]};
  const double e2[3] = {norm2(v[1] - v[0]), norm2(v[2] - v[1]), norm2(v[0] - v[2])};
  const int longest = e2[0] >= e2[1] && e2[0] >= e2[2] ? 0 : (e2[1] >= e2[2] ? 1 : 2);
  const double length = std::sqrt(e2[longest]);
  // The caps only keep the arithmetic finite: build_point_shell refuses a total past kMaxCoverageProbes.
  const double cap = double(int64_t(1) << 40);
  const double m = std::clamp(std::ceil(length / (std::sqrt(3.0) * delta)), 1.0, cap);
  const double lattice = (m + 1) * (m + 2) / 2;
  p.a = v[longest], p.b = v[(longest + 1) % 3], p.c = v[(longest + 2) % 3];
  const Vec3 u = length > 0 ? (p.b - p.a) * (1 / length) : Vec3{0, 0, 0};
  const double height = norm((p.c - p.a) - u * dot(p.c - p.a, u));
  p.step = 2 * delta / std::sqrt(5.0);
  const double k = std::clamp(std::ceil(height / p.step), 1.0, cap);
  const double rows = (k + 1) * (std::min(length / p.step, cap) / 2 + 2);
  if (lattice <= 4 * rows) {
    p.a = v[0], p.b = v[1],
    p.c = v[2];  // the lattice from the first corner, as the fill has always visited it
    p.m = int64_t(m);
    p.count = uint64_t(std::min(lattice, 1e19));
  } else {
    p.rows = int64_t(k);
    p.count = uint64_t(std::min(rows, 1e19));
  }
  return p;
}

template <class Fn>
void for_each_probe(const TriangleMesh& mesh, size_t t, double delta, Fn&& fn) {
  const ProbePlan p = plan_probes(mesh, t, delta);
  if (p.m > 0) {
    const double inv = 1.0 / double(p.m);
    for (int64_t i = 0; i <= p.m; ++i) {
      const Vec3 row = p.a + (p.b - p.a) * (double(i) * inv);
      for (int64_t j = 0, jmax = p.m - i; j <= jmax; ++j) fn(row + (p.c - p.a) * (double(j) * inv));
    }
    return;
  }
  for (int64_t k = 0; k <= p.rows; ++k) {
    const double s = double(k) / double(p.rows);
    const Vec3 left = p.a + (p.c - p.a) * s, right = p.b + (p.c - p.b) * s;
    const int64_t n = std::max<int64_t>(1, int64_t(std::ceil(norm(right - left) / p.step)));
    for (int64_t j = 0; j <= n; ++j) fn(left + (right - left) * (double(j) / double(n)));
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

uint64_t coverage_probe_count(const TriangleMesh& mesh, double spacing) {
  uint64_t total = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    total += plan_probes(mesh, t, spacing / 4).count;
    if (total > (uint64_t(1) << 62)) break;
  }
  return total;
}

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
  const size_t most = std::max<size_t>(4 * samples.size(), max_added_floor);
  for (uint32_t t : gap_triangles) {
    for_each_probe(mesh, t, delta, [&](Vec3 q) {
      if (rep.added > most) return;
      const double d2 = std::min(grid.nearest2_within(q, reach), added.nearest2_within(q));
      if (d2 <= reach * reach) {
        gap2 = std::max(gap2, d2);
        return;
      }
      added.add(q);
      samples.push_back({q, t});
      ++rep.added;
    });
    if (rep.added > most) {
      rep.too_many = most;
      break;
    }
  }
  rep.probe_gap = std::sqrt(gap2);
  rep.bound = rep.probe_gap + delta;
  return rep;
}

}  // namespace voxshell
