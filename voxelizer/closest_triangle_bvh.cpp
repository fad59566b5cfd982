#include "voxelizer/closest_triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace voxshell {

TriangleBvh::TriangleBvh(std::vector<Triangle> triangles) : tris_(std::move(triangles)) {
  if (tris_.empty()) return;
  std::vector<Vec3> centroids(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) centroids[i] = (tris_[i].a + tris_[i].b + tris_[i].c) / 3.0;
  std::vector<uint32_t> order(tris_.size());
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(tris_.size() / 2 + 1);
  build(0, uint32_t(tris_.size()), centroids, order);
  std::vector<Triangle> sorted(tris_.size());
  for (size_t k = 0; k < order.size(); ++k) sorted[k] = tris_[order[k]];
  tris_ = std::move(sorted);
  spheres_.resize(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    const Triangle& t = tris_[i];
    const Vec3 c = (t.a + t.b + t.c) / 3.0;
    spheres_[i] = {c, std::sqrt(std::max({norm2(t.a - c), norm2(t.b - c), norm2(t.c - c)}))};
  }
}

// Builds over order[begin, end), a permutation of the triangles, which are gathered in that order afterwards.
uint32_t TriangleBvh::build(uint32_t begin, uint32_t end, const std::vector<Vec3>& centroids,
                            std::vector<uint32_t>& order) {
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.push_back({});
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  Vec3 clo = lo, chi = hi;
  for (uint32_t k = begin; k < end; ++k) {
    const Triangle& t = tris_[order[k]];
    lo = vmin(lo, vmin(t.a, vmin(t.b, t.c)));
    hi = vmax(hi, vmax(t.a, vmax(t.b, t.c)));
    clo = vmin(clo, centroids[order[k]]);
    chi = vmax(chi, centroids[order[k]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  const uint32_t n = end - begin;
  if (n <= 4) {
    nodes_[index].first_or_right = begin;
    nodes_[index].count = n;
    return index;
  }
  const Vec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = begin + n / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  build(begin, mid, centroids, order);
  const uint32_t right = build(mid, end, centroids, order);
  nodes_[index].first_or_right = right;
  nodes_[index].count = 0;
  return index;
}

TriangleBvh::Hit TriangleBvh::nearest(Vec3 p, double limit2, uint32_t hint) const {
  Hit best{limit2, kNone, {}, TriFeature::kFace};
  if (nodes_.empty()) return best;
  if (hint != kNone && hint < tris_.size()) {
    const Triangle& t = tris_[hint];
    ClosestPoint cp = closest_on_triangle(p, t.a, t.b, t.c, t.degenerate);
    if (cp.dist2 < best.dist2) best = {cp.dist2, hint, cp.point, cp.feature};
  }
  struct Entry {
    uint32_t node;
    double d2;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_dist2(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best.dist2) continue;
    const Node& node = nodes_[e.node];
    if (node.count) {
      for (uint32_t i = node.first_or_right, end = node.first_or_right + node.count; i < end; ++i) {
        if (i == hint) continue;
        // The triangle lies in its bounding sphere: skip it when the sphere is already farther than the best.
        const double dc = norm(p - spheres_[i].centre) - spheres_[i].radius;
        if (dc > 0 && dc * dc >= best.dist2) continue;
        const Triangle& t = tris_[i];
        ClosestPoint cp = closest_on_triangle(p, t.a, t.b, t.c, t.degenerate);
        if (cp.dist2 < best.dist2) best = {cp.dist2, i, cp.point, cp.feature};
      }
      continue;
    }
    const uint32_t l = e.node + 1, r = node.first_or_right;
    const double dl = box_dist2(p, nodes_[l].lo, nodes_[l].hi);
    const double dr = box_dist2(p, nodes_[r].lo, nodes_[r].hi);
    // Push the farther child first so that the nearer one is visited next.
    if (dl <= dr) {
      if (dr < best.dist2) stack[top++] = {r, dr};
      if (dl < best.dist2) stack[top++] = {l, dl};
    } else {
      if (dl < best.dist2) stack[top++] = {l, dl};
      if (dr < best.dist2) stack[top++] = {r, dr};
    }
  }
  return best;
}

}  // namespace voxshell
