#include "pointshell/sphere_hierarchy.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <numeric>

namespace voxshell {
namespace {

constexpr uint32_t kLeafSize = 8;

struct Range {
  uint32_t first, count;
};

// Splits order[r) at the median of its longest box side; returns the two halves.
void split(const std::vector<std::array<float, 3>>& pts, std::vector<uint32_t>& order, Range r,
           Range out[2]) {
  float lo[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, hi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
  for (uint32_t k = r.first; k < r.first + r.count; ++k)
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], pts[order[k]][a]), hi[a] = std::max(hi[a], pts[order[k]][a]);
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  const uint32_t mid = r.first + r.count / 2;
  std::nth_element(order.begin() + r.first, order.begin() + mid, order.begin() + r.first + r.count,
                   [&](uint32_t x, uint32_t y) {
                     return pts[x][axis] < pts[y][axis] || (pts[x][axis] == pts[y][axis] && x < y);
                   });
  out[0] = {r.first, mid - r.first};
  out[1] = {mid, r.first + r.count - mid};
}

}  // namespace

std::vector<vs_pointshell_node> build_sphere_hierarchy(std::vector<std::array<float, 3>>& points,
                                                       std::vector<std::array<float, 3>>& normals) {
  const uint32_t n = uint32_t(points.size());
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Breadth-first: ranges are split as they are dequeued, so children are appended after every earlier node.
  std::vector<Range> ranges{{0, n}};
  std::vector<std::pair<uint32_t, uint32_t>> children;  // first child, count, per node
  for (size_t i = 0; i < ranges.size(); ++i) {
    const Range r = ranges[i];
    if (r.count <= kLeafSize) {
      children.emplace_back(0, 0);
      continue;
    }
    Range halves[2], quarters[4];
    split(points, order, r, halves);
    split(points, order, halves[0], quarters);
    split(points, order, halves[1], quarters + 2);
    children.emplace_back(uint32_t(ranges.size()), 4);
    for (const Range& q : quarters) ranges.push_back(q);
  }
  // Points in tree order: each range's points contiguous.
  std::vector<std::array<float, 3>> p2(n), n2(n);
  for (uint32_t k = 0; k < n; ++k) p2[k] = points[order[k]], n2[k] = normals[order[k]];
  points.swap(p2);
  normals.swap(n2);

  std::vector<vs_pointshell_node> nodes(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    const Range r = ranges[i];
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL},
           mean[3] = {0, 0, 0};
    for (uint32_t k = r.first; k < r.first + r.count; ++k)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], double(points[k][a])), hi[a] = std::max(hi[a], double(points[k][a]));
        mean[a] += points[k][a] / double(r.count);
      }
    vs_pointshell_node& nd = nodes[i];
    std::memset(&nd, 0, sizeof nd);
    for (int a = 0; a < 3; ++a) nd.center[a] = float(0.5 * (lo[a] + hi[a]));
    double r2 = 0, best = HUGE_VAL;
    uint32_t rep = r.first;
    for (uint32_t k = r.first; k < r.first + r.count; ++k) {
      double dc = 0, dm = 0;
      for (int a = 0; a < 3; ++a) {
        dc += (points[k][a] - double(nd.center[a])) * (points[k][a] - double(nd.center[a]));
        dm += (points[k][a] - mean[a]) * (points[k][a] - mean[a]);
      }
      r2 = std::max(r2, dc);
      if (dm < best) best = dm, rep = k;
    }
    // Outwards: a float radius that still contains every float point when a test is computed in float.
    const double radius = std::sqrt(r2);
    float fr = float(radius * (1 + 1e-6) + 1e-30);
    while (double(fr) < radius) fr = std::nextafter(fr, FLT_MAX);
    nd.radius = fr;
    nd.first = r.first;
    nd.count = r.count;
    nd.first_child = children[i].first;
    nd.child_count = children[i].second;
    nd.representative = rep;
  }
  return nodes;
}

}  // namespace voxshell
