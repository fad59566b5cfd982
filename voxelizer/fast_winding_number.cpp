#include "voxelizer/fast_winding_number.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace voxshell {

double triangle_winding(Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 x = a - q, y = b - q, z = c - q;
  const double lx = norm(x), ly = norm(y), lz = norm(z);
  const double det = dot(x, cross(y, z));
  const double den = lx * ly * lz + dot(x, y) * lz + dot(y, z) * lx + dot(z, x) * ly;
  return std::atan2(det, den) / (2.0 * M_PI);
}

FastWindingNumber::FastWindingNumber(const std::vector<Vec3>& vertices,
                                     const std::vector<std::array<uint32_t, 3>>& triangles, double beta)
    : beta2_(beta * beta) {
  // Long triangles make every node that holds them wide, so that no node is ever far and a query degrades to
  // summing every triangle. Solid angles add up, so splitting long triangles (midpoints, in four) changes
  // nothing but the tree: edges longer than 1/32 of the bounding box diagonal are cut, into at most 4^2
  // pieces.
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& v : vertices) {
    lo = vmin(lo, v);
    hi = vmax(hi, v);
  }
  const double max_edge2 = vertices.empty() ? 0 : norm2(hi - lo) / (32.0 * 32.0);
  std::vector<Vec3> centroids;
  a_.reserve(triangles.size());
  b_.reserve(triangles.size());
  c_.reserve(triangles.size());
  centroids.reserve(triangles.size());
  struct Piece {
    Vec3 a, b, c;
    int depth;
  };
  std::vector<Piece> stack;
  for (const auto& t : triangles) {
    stack.push_back({vertices[t[0]], vertices[t[1]], vertices[t[2]], 0});
    while (!stack.empty()) {
      const Piece p = stack.back();
      stack.pop_back();
      if (norm2(cross(p.b - p.a, p.c - p.a)) == 0) continue;  // zero area: no solid angle
      const double e2 = std::max({norm2(p.b - p.a), norm2(p.c - p.b), norm2(p.a - p.c)});
      if (e2 > max_edge2 && p.depth < 2) {
        const Vec3 ab = (p.a + p.b) * 0.5, bc = (p.b + p.c) * 0.5, ca = (p.c + p.a) * 0.5;
        stack.push_back({p.a, ab, ca, p.depth + 1});
        stack.push_back({ab, p.b, bc, p.depth + 1});
        stack.push_back({ca, bc, p.c, p.depth + 1});
        stack.push_back({ab, bc, ca, p.depth + 1});
        continue;
      }
      a_.push_back(p.a);
      b_.push_back(p.b);
      c_.push_back(p.c);
      centroids.push_back((p.a + p.b + p.c) / 3.0);
    }
  }
  if (a_.empty()) return;
  order_.resize(a_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<Vec3> area_normal(a_.size());
  for (size_t i = 0; i < a_.size(); ++i) area_normal[i] = cross(b_[i] - a_[i], c_[i] - a_[i]) * 0.5;
  nodes_.resize(node_count(uint32_t(a_.size())));
  build(0, uint32_t(a_.size()), 0, centroids, area_normal);
  auto gather = [&](std::vector<Vec3>& v) {
    std::vector<Vec3> g(v.size());
    for (size_t k = 0; k < v.size(); ++k) g[k] = v[order_[k]];
    v = std::move(g);
  };
  gather(a_);
  gather(b_);
  gather(c_);
  order_.clear();
  order_.shrink_to_fit();
}

// The split is always at the median, so every node's depth-first position is known before building and the
// halves are built in parallel.
uint32_t FastWindingNumber::node_count(uint32_t n) {
  return n <= 8 ? 1 : 1 + node_count(n / 2) + node_count(n - n / 2);
}

void FastWindingNumber::build(uint32_t begin, uint32_t end, uint32_t index,
                              const std::vector<Vec3>& centroids, const std::vector<Vec3>& area_normal) {
  // Builds node `index` over order_[begin, end), an index permutation; the triangles are gathered in that
  // order afterwards.
  Node nd{};
  nd.lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
  nd.hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  Vec3 clo = nd.lo, chi = nd.hi, weighted{0, 0, 0};
  double area_sum = 0;
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t i = order_[k];
    nd.lo = vmin(nd.lo, vmin(a_[i], vmin(b_[i], c_[i])));
    nd.hi = vmax(nd.hi, vmax(a_[i], vmax(b_[i], c_[i])));
    clo = vmin(clo, centroids[i]);
    chi = vmax(chi, centroids[i]);
    const double area = norm(area_normal[i]);
    nd.area_normal += area_normal[i];
    weighted += centroids[i] * area;
    area_sum += area;
  }
  nd.center = area_sum > 0 ? weighted / area_sum : (nd.lo + nd.hi) * 0.5;
  double r2 = 0;
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t i = order_[k];
    r2 = std::max({r2, norm2(a_[i] - nd.center), norm2(b_[i] - nd.center), norm2(c_[i] - nd.center)});
  }
  nd.radius2 = r2;
  const uint32_t n = end - begin;
  if (n <= 8) {
    nd.first_or_right = begin;
    nd.count = n;
    nodes_[index] = nd;
    return;
  }
  const Vec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = begin + n / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  nd.first_or_right = index + 1 + node_count(n / 2);
  nd.count = 0;
  nodes_[index] = nd;
  auto left = [&] { build(begin, mid, index + 1, centroids, area_normal); };
  auto right = [&] { build(mid, end, nd.first_or_right, centroids, area_normal); };
  if (n > 4096) {
    tbb::parallel_invoke(left, right);
  } else {
    left();
    right();
  }
}

double FastWindingNumber::operator()(Vec3 q) const {
  if (nodes_.empty()) return 0;
  double w = 0;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& nd = nodes_[stack[--top]];
    const Vec3 d = nd.center - q;
    const double d2 = norm2(d);
    if (d2 > beta2_ * nd.radius2) {
      w += dot(d, nd.area_normal) / (4.0 * M_PI * d2 * std::sqrt(d2));
      continue;
    }
    if (nd.count) {
      for (uint32_t i = nd.first_or_right; i < nd.first_or_right + nd.count; ++i)
        w += triangle_winding(q, a_[i], b_[i], c_[i]);
      continue;
    }
    const uint32_t self = uint32_t(&nd - nodes_.data());
    stack[top++] = self + 1;
    stack[top++] = nd.first_or_right;
  }
  return w;
}

double FastWindingNumber::exact(Vec3 q) const {
  double w = 0;
  for (size_t i = 0; i < a_.size(); ++i) w += triangle_winding(q, a_[i], b_[i], c_[i]);
  return w;
}

}  // namespace voxshell
