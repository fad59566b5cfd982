#include "voxelizer/closest_triangle_bvh.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numeric>

#include "voxelizer/bvh4_traversal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace voxshell {
namespace {

float round_down(double x) {
  float f = float(x);
  return double(f) > x ? std::nextafter(f, -FLT_MAX) : f;
}
float round_up(double x) {
  float f = float(x);
  return double(f) < x ? std::nextafter(f, FLT_MAX) : f;
}

double area(Vec3 lo, Vec3 hi) {
  const Vec3 e = hi - lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

}  // namespace

TriangleBvh::TriangleBvh(std::vector<Triangle> triangles) : tris_(std::move(triangles)) {
  if (tris_.empty()) return;
  std::vector<Vec3> centroids(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) centroids[i] = (tris_[i].a + tris_[i].b + tris_[i].c) / 3.0;
  std::vector<uint32_t> order(tris_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::vector<BinaryNode> bin(binary_node_count(uint32_t(tris_.size())));
  build(0, uint32_t(tris_.size()), 0, centroids, order, bin);
  std::vector<Triangle> sorted(tris_.size());
  for (size_t k = 0; k < order.size(); ++k) sorted[k] = tris_[order[k]];
  tris_ = std::move(sorted);
  extent_ = std::max({std::fabs(bin[0].lo.x), std::fabs(bin[0].lo.y), std::fabs(bin[0].lo.z),
                      std::fabs(bin[0].hi.x), std::fabs(bin[0].hi.y), std::fabs(bin[0].hi.z)});
  nodes_.reserve(bin.size() / 2 + 1);
  if (bin[0].count) {
    // A single leaf: a root with one child.
    nodes_.emplace_back();
    Node4& root = nodes_[0];
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 4; ++s) root.lo[a][s] = FLT_MAX, root.hi[a][s] = -FLT_MAX;
    for (int s = 0; s < 4; ++s) root.child[s] = kLeafBit;
    for (int a = 0; a < 3; ++a)
      root.lo[a][0] = round_down(bin[0].lo[a]), root.hi[a][0] = round_up(bin[0].hi[a]);
    root.child[0] = make_leaf(bin[0]);
  } else {
    collapse(bin, 0);
  }
  prepare_block_data();
}

// Nodes of the binary tree over n triangles: the split is always at the median, so the count, and with it
// every node's position in depth-first order, is known before building, and the halves can be built in
// parallel.
uint32_t TriangleBvh::binary_node_count(uint32_t n) {
  return n <= 4 ? 1 : 1 + binary_node_count(n / 2) + binary_node_count(n - n / 2);
}

// Builds node `index` over order[begin, end), a permutation of the triangles, which are gathered in that
// order afterwards.
void TriangleBvh::build(uint32_t begin, uint32_t end, uint32_t index, const std::vector<Vec3>& centroids,
                        std::vector<uint32_t>& order, std::vector<BinaryNode>& nodes) const {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  Vec3 clo = lo, chi = hi;
  for (uint32_t k = begin; k < end; ++k) {
    const Triangle& t = tris_[order[k]];
    lo = vmin(lo, vmin(t.a, vmin(t.b, t.c)));
    hi = vmax(hi, vmax(t.a, vmax(t.b, t.c)));
    clo = vmin(clo, centroids[order[k]]);
    chi = vmax(chi, centroids[order[k]]);
  }
  BinaryNode& node = nodes[index];
  node.lo = lo;
  node.hi = hi;
  const uint32_t n = end - begin;
  if (n <= 4) {
    node.first_or_right = begin;
    node.count = n;
    return;
  }
  const Vec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t mid = begin + n / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  const uint32_t right = index + 1 + binary_node_count(n / 2);
  node.first_or_right = right;
  node.count = 0;
  auto left_half = [&] { build(begin, mid, index + 1, centroids, order, nodes); };
  auto right_half = [&] { build(mid, end, right, centroids, order, nodes); };
  if (n > 4096) {
    tbb::parallel_invoke(left_half, right_half);
  } else {
    left_half();
    right_half();
  }
}

uint32_t TriangleBvh::make_leaf(const BinaryNode& b) {
  Leaf4 leaf{};
  leaf.first = b.first_or_right;
  leaf.count = b.count;
  for (uint32_t s = 0; s < 4; ++s) {
    if (s >= b.count) {
      leaf.r[s] = -FLT_MAX;  // never passes the sphere test
      continue;
    }
    const Triangle& t = tris_[b.first_or_right + s];
    const Vec3 c = (t.a + t.b + t.c) / 3.0;
    Vec3 n = cross(t.b - t.a, t.c - t.a);
    const double len = norm(n);
    n = t.degenerate || !(len > 0) ? Vec3{0, 0, 0} : n / len;
    const double r = std::sqrt(std::max({norm2(t.a - c), norm2(t.b - c), norm2(t.c - c)}));
    for (int a = 0; a < 3; ++a) leaf.c[a][s] = float(c[a]), leaf.n[a][s] = float(n[a]);
    leaf.r[s] = round_up(r);
  }
  leaves_.push_back(leaf);
  return kLeafBit | uint32_t(leaves_.size() - 1);
}

// The 4-wide node for inner binary node b: its children, with the largest inner child opened until four.
uint32_t TriangleBvh::collapse(const std::vector<BinaryNode>& bin, uint32_t b) {
  uint32_t kids[4] = {b + 1, bin[b].first_or_right, 0, 0};
  int n = 2;
  while (n < 4) {
    int open = -1;
    double best = -1;
    for (int s = 0; s < n; ++s)
      if (!bin[kids[s]].count && area(bin[kids[s]].lo, bin[kids[s]].hi) > best)
        best = area(bin[kids[s]].lo, bin[kids[s]].hi), open = s;
    if (open < 0) break;
    const uint32_t o = kids[open];
    kids[open] = o + 1;
    kids[n++] = bin[o].first_or_right;
  }
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.emplace_back();
  for (int s = 0; s < 4; ++s) {
    uint32_t child = kLeafBit;  // an empty leaf in unused slots
    Vec3 lo{FLT_MAX, FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX, -FLT_MAX};
    if (s < n) {
      const BinaryNode& c = bin[kids[s]];
      lo = c.lo;
      hi = c.hi;
      child = c.count ? make_leaf(c) : collapse(bin, kids[s]);
    }
    Node4& node = nodes_[index];  // collapse() may have grown nodes_
    for (int a = 0; a < 3; ++a) node.lo[a][s] = round_down(lo[a]), node.hi[a][s] = round_up(hi[a]);
    node.child[s] = child;
  }
  return index;
}

TriangleBvh::Hit TriangleBvh::nearest(Vec3 p, double limit2, uint32_t hint) const {
  Hit best{limit2, kNone, {}, TriFeature::kFace};
  if (nodes_.empty()) return best;
  // Float pruning threshold: the squared best distance widened by more than the rounding of p and of the
  // float arithmetic (a few ulps of the largest coordinate), so that no box or bound below the best is ever
  // pruned.
  const double margin =
      32.0 * double(FLT_EPSILON) * std::max({extent_, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1.0});
  auto threshold = [margin](double d2) -> float {
    if (!(d2 < 1e30)) return FLT_MAX;
    const double r = std::sqrt(d2) + margin;
    return round_up(r * r * (1 + 4 * double(FLT_EPSILON)));
  };
  float thr = threshold(best.dist2);
  // Among equidistant triangles the lowest index wins, as in a brute-force search.
  auto consider = [&](uint32_t i) {
    const Triangle& t = tris_[i];
    const ClosestPoint cp = closest_on_triangle(p, t.a, t.b, t.c, t.degenerate);
    if (cp.dist2 < best.dist2 || (cp.dist2 == best.dist2 && best.triangle != kNone && i < best.triangle)) {
      best = {cp.dist2, i, cp.point, cp.feature};
      thr = threshold(best.dist2);
    }
  };
  if (hint != kNone && hint < tris_.size()) consider(hint);
  const float px = float(p.x), py = float(p.y), pz = float(p.z);

  bvh4::Entry stack[256];
  int top = 0;
  stack[top++] = {0, 0.0f};
  const float q[3] = {px, py, pz};
#if defined(__SSE2__)
  const __m128 vx = _mm_set1_ps(px), vy = _mm_set1_ps(py), vz = _mm_set1_ps(pz), zero = _mm_setzero_ps();
#endif
  while (top > 0) {
    const bvh4::Entry e = stack[--top];
    if (e.d2 > thr) continue;
    if (e.ref & kLeafBit) {
      const Leaf4& leaf = leaves_[e.ref & ~kLeafBit];
      // Lower bounds of the four triangle distances, in float: outside the bounding sphere, off the plane.
      alignas(16) float lb2[4];
#if defined(__SSE2__)
      {
        const __m128 qx = _mm_sub_ps(vx, _mm_load_ps(leaf.c[0])), qy = _mm_sub_ps(vy, _mm_load_ps(leaf.c[1])),
                     qz = _mm_sub_ps(vz, _mm_load_ps(leaf.c[2]));
        const __m128 dc = _mm_sub_ps(
            _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(qx, qx), _mm_mul_ps(qy, qy)), _mm_mul_ps(qz, qz))),
            _mm_load_ps(leaf.r));
        const __m128 dp = _mm_add_ps(
            _mm_add_ps(_mm_mul_ps(qx, _mm_load_ps(leaf.n[0])), _mm_mul_ps(qy, _mm_load_ps(leaf.n[1]))),
            _mm_mul_ps(qz, _mm_load_ps(leaf.n[2])));
        const __m128 lb = _mm_max_ps(_mm_max_ps(dc, _mm_max_ps(dp, _mm_sub_ps(zero, dp))), zero);
        _mm_store_ps(lb2, _mm_mul_ps(lb, lb));
      }
#else
      for (int s = 0; s < 4; ++s) {
        const float qx = px - leaf.c[0][s], qy = py - leaf.c[1][s], qz = pz - leaf.c[2][s];
        const float dc = std::sqrt(qx * qx + qy * qy + qz * qz) - leaf.r[s];
        const float dp = std::fabs(qx * leaf.n[0][s] + qy * leaf.n[1][s] + qz * leaf.n[2][s]);
        const float lb = std::max(std::max(dc, dp), 0.0f);
        lb2[s] = lb * lb;
      }
#endif
      for (uint32_t s = 0; s < leaf.count; ++s)
        if (lb2[s] <= thr && leaf.first + s != hint) consider(leaf.first + s);
      continue;
    }
    const Node4& node = nodes_[e.ref];
    float d2[4];
    bvh4::child_d2(node.lo, node.hi, q, q, d2);
    top = bvh4::push_children(node.child, d2, thr, stack, top);
  }
  return best;
}

}  // namespace voxshell
