// Nearest triangles for a block of eight points (a 2x2x2 group of voxel centres) in one traversal of the 4-wide
// BVH, with the point-triangle distances of all eight points computed at once in float SIMD and then confirmed in
// double. The idea of tracing coherent queries together follows Wald, Slusallek, Benthin and Wagner, "Interactive
// rendering with coherent ray tracing" (2001); the float filter with a proven error margin followed by an exact
// recomputation is the usual filtered-predicate pattern (Shewchuk 1997), applied to distances.
//
// Float pass: for each point, the triangle distances are evaluated in float and the best is tracked; every
// triangle whose float distance is within 2M of the point's best so far is kept as a candidate. M is 2^-16 of the
// largest coordinate magnitude, at least 16 times the float error (below 2^-20 of it: coordinates are rounded to
// float once, every later operation works on differences, and near the border of a Voronoi region of the triangle
// the two formulas it chooses between agree to that error). The truly nearest triangle is always kept: its float
// distance is at most its true distance + M, which is at most the best float distance + 2M.
// Double pass: the candidates that are still within 2M of the final best are evaluated with
// closest_on_triangle() in double, so results are bit-identical to a brute-force search in double. A point with
// too many candidates (many triangles at nearly the same distance, as at the centre of a sphere) falls back to
// the scalar query.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

#include "voxelizer/closest_triangle_bvh.h"
#include "voxelizer/bvh4_traversal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// Not under the sanitizers: an ifunc resolver runs before their runtime is set up.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define VOXSHELL_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VOXSHELL_SIMD_CLONES
#endif

// The helpers take and return 32-byte vectors; they are always inlined, so the ABI note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
#define VOXSHELL_INLINE inline __attribute__((always_inline))

namespace voxshell {
namespace {

typedef float f8 __attribute__((vector_size(32)));
typedef int32_t i8 __attribute__((vector_size(32)));

VOXSHELL_INLINE f8 load8(const float* p) {
  f8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
VOXSHELL_INLINE void store8(float* p, const f8& v) { std::memcpy(p, &v, sizeof v); }
VOXSHELL_INLINE bool any8(const i8& m) {
  uint64_t w[4];
  std::memcpy(w, &m, sizeof w);
  return (w[0] | w[1] | w[2] | w[3]) != 0;
}
VOXSHELL_INLINE f8 splat(float x) { return f8{x, x, x, x, x, x, x, x}; }
// Vector conditionals (GCC and Clang): blends, and min / max instructions for the compare-and-pick forms.
VOXSHELL_INLINE f8 select(const i8& m, const f8& a, const f8& b) { return m ? a : b; }
VOXSHELL_INLINE f8 vmin8(const f8& a, const f8& b) { return a < b ? a : b; }
VOXSHELL_INLINE f8 vmax8(const f8& a, const f8& b) { return a > b ? a : b; }

float round_up_f(double x) {
  float f = float(x);
  return double(f) < x ? std::nextafter(f, FLT_MAX) : f;
}

// Squared distance from the eight points to segment v + t e, t in [0, 1] (il2 = 1 / |e|^2, 0 for a point).
VOXSHELL_INLINE f8 segment_d2(const f8& qx, const f8& qy, const f8& qz, const float* e, float il2) {
  const f8 ex = splat(e[0]), ey = splat(e[1]), ez = splat(e[2]);
  f8 t = (qx * ex + qy * ey + qz * ez) * splat(il2);
  t = vmin8(vmax8(t, splat(0.0f)), splat(1.0f));
  const f8 rx = qx - t * ex, ry = qy - t * ey, rz = qz - t * ez;
  return rx * rx + ry * ry + rz * rz;
}

}  // namespace

void TriangleBvh::prepare_block_data() {
  tri_f_.resize(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    const Triangle& t = tris_[i];
    TriF& f = tri_f_[i];
    const Vec3 v[3] = {t.a, t.b, t.c};
    const Vec3 n_raw = cross(t.b - t.a, t.c - t.a);
    const double nl = norm(n_raw);
    const bool flat = t.degenerate || !(nl > 0);
    const Vec3 n = flat ? Vec3{0, 0, 0} : n_raw / nl;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = v[(k + 1) % 3] - v[k];
      const double l2 = norm2(e);
      // Inward normal of edge k in the triangle's plane: positive on the triangle's side.
      const Vec3 m = flat ? Vec3{0, 0, 0} : cross(n, e) / std::sqrt(l2);
      for (int a = 0; a < 3; ++a) {
        f.v[k][a] = float(v[k][a]);
        f.e[k][a] = float(e[a]);
        f.m[k][a] = float(m[a]);
      }
      f.il2[k] = l2 > 0 ? float(1.0 / l2) : 0.0f;
    }
    for (int a = 0; a < 3; ++a) f.n[a] = float(n[a]);
    f.inside_off = flat ? 1.0f : 0.0f;  // a flat triangle has no face region: only its edges count
    const Vec3 c = (t.a + t.b + t.c) / 3.0;
    for (int a = 0; a < 3; ++a) f.centre[a] = float(c[a]);
    f.radius = round_up_f(std::sqrt(std::max({norm2(t.a - c), norm2(t.b - c), norm2(t.c - c)})));
  }
}

VOXSHELL_SIMD_CLONES
void TriangleBvh::nearest_block(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                                int hint_count, Hit* out) const {
  constexpr int kMaxCandidates = 24;
  struct Candidate {
    uint32_t tri;
    float d2;
  };
  Candidate cand[8][kMaxCandidates];
  int ncand[8] = {};
  uint32_t overflow = 0;

  double scale = std::max(extent_, 1.0);
  for (int l = 0; l < 8; ++l) {
    out[l] = {limit2[l], kNone, {}, TriFeature::kFace};
    if (active >> l & 1) scale = std::max({scale, std::fabs(p[l].x), std::fabs(p[l].y), std::fabs(p[l].z)});
  }
  if (nodes_.empty() || !active) return;
  // M bounds the float error of any distance or bound below (a few ulps of the largest coordinate, as
  // coordinates are rounded to float once and every later operation works on differences of similar size).
  const float m2 = float(2.0 * std::ldexp(scale, -16));

  alignas(32) float px_[8], py_[8], pz_[8], best2_[8], bestd_[8], thr_[8];
  float plo[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, phi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
  for (int l = 0; l < 8; ++l) {
    const bool on = active >> l & 1;
    const Vec3 q = on ? p[l] : p[__builtin_ctz(active)];
    px_[l] = float(q.x), py_[l] = float(q.y), pz_[l] = float(q.z);
    // Best squared float distance so far; an inactive lane accepts nothing.
    best2_[l] = on ? (limit2[l] < 1e30 ? round_up_f(limit2[l]) : FLT_MAX) : -1.0f;
    if (on) {
      plo[0] = std::min(plo[0], px_[l]), plo[1] = std::min(plo[1], py_[l]), plo[2] = std::min(plo[2], pz_[l]);
      phi[0] = std::max(phi[0], px_[l]), phi[1] = std::max(phi[1], py_[l]), phi[2] = std::max(phi[2], pz_[l]);
    }
  }
  const f8 px = load8(px_), py = load8(py_), pz = load8(pz_);
  f8 best2 = load8(best2_);
  // bestd: the best distance; thr: the candidate threshold (bestd + 2M)^2; thr_node: the largest, for boxes.
  f8 bestd, thr;
  float thr_node = 0;
  auto refresh = [&]() __attribute__((always_inline)) {
    store8(best2_, best2);
    thr_node = 0;
    for (int l = 0; l < 8; ++l) {
      const float b2 = best2_[l];
      if (b2 < 0) {
        bestd_[l] = -FLT_MAX, thr_[l] = -1.0f;
      } else if (b2 >= FLT_MAX) {
        bestd_[l] = FLT_MAX, thr_[l] = FLT_MAX;
      } else {
        const float b = std::sqrt(b2) + m2;
        bestd_[l] = b - m2, thr_[l] = b * b;
      }
      thr_node = std::max(thr_node, thr_[l]);
    }
    bestd = load8(bestd_);
    thr = load8(thr_);
  };
  refresh();

  auto visit = [&](uint32_t i) __attribute__((always_inline)) {
    const TriF& t = tri_f_[i];
    // Cheap reject for all eight points: farther than the threshold from the triangle's plane or bounding sphere.
    const f8 ax = px - splat(t.v[0][0]), ay = py - splat(t.v[0][1]), az = pz - splat(t.v[0][2]);
    const f8 h = ax * splat(t.n[0]) + ay * splat(t.n[1]) + az * splat(t.n[2]);
    {
      const f8 cx = px - splat(t.centre[0]), cy = py - splat(t.centre[1]), cz = pz - splat(t.centre[2]);
      const f8 dc2 = cx * cx + cy * cy + cz * cz;
      const f8 reach = bestd + splat(m2 + t.radius);
      if (!any8((dc2 <= reach * reach) & (h * h <= thr))) return;
    }
    const f8 bx = px - splat(t.v[1][0]), by = py - splat(t.v[1][1]), bz = pz - splat(t.v[1][2]);
    const f8 cx = px - splat(t.v[2][0]), cy = py - splat(t.v[2][1]), cz = pz - splat(t.v[2][2]);
    const f8 s0 = ax * splat(t.m[0][0]) + ay * splat(t.m[0][1]) + az * splat(t.m[0][2]) - splat(t.inside_off);
    const f8 s1 = bx * splat(t.m[1][0]) + by * splat(t.m[1][1]) + bz * splat(t.m[1][2]);
    const f8 s2 = cx * splat(t.m[2][0]) + cy * splat(t.m[2][1]) + cz * splat(t.m[2][2]);
    const i8 inside = (s0 >= 0) & (s1 >= 0) & (s2 >= 0);
    const f8 edges = vmin8(vmin8(segment_d2(ax, ay, az, t.e[0], t.il2[0]), segment_d2(bx, by, bz, t.e[1], t.il2[1])),
                           segment_d2(cx, cy, cz, t.e[2], t.il2[2]));
    const f8 d2 = select(inside, h * h, edges);
    const i8 keep = d2 <= thr;
    if (!any8(keep)) return;
    for (int l = 0; l < 8; ++l) {
      if (!keep[l]) continue;
      if (ncand[l] == kMaxCandidates) {
        // Drop the candidates that the best has since overtaken; give up on the lane if none.
        int w = 0;
        for (int c = 0; c < ncand[l]; ++c)
          if (cand[l][c].d2 <= thr_[l]) cand[l][w++] = cand[l][c];
        ncand[l] = w;
        if (w == kMaxCandidates) {
          overflow |= 1u << l;
          continue;
        }
      }
      cand[l][ncand[l]++] = {i, d2[l]};
    }
    // A float distance below the best lowers the best; the candidates keep the exact decision for later.
    const i8 lower = d2 < best2;
    if (any8(lower)) {
      best2 = select(lower, d2, best2);
      refresh();
    }
  };

  for (int k = 0; k < hint_count; ++k)
    if (hints[k] < tris_.size()) visit(hints[k]);

  bvh4::Entry stack[256];
  int top = 0;
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const bvh4::Entry e = stack[--top];
    if (e.d2 > thr_node) continue;
    if (e.ref & kLeafBit) {
      const Leaf4& leaf = leaves_[e.ref & ~kLeafBit];
      for (uint32_t s = 0; s < leaf.count; ++s) visit(leaf.first + s);
      continue;
    }
    const Node4& node = nodes_[e.ref];
    float d2[4];
    bvh4::child_d2(node.lo, node.hi, plo, phi, d2);
    top = bvh4::push_children(node.child, d2, thr_node, stack, top);
  }

  // Double pass: the surviving candidates of each point, exactly.
  for (int l = 0; l < 8; ++l) {
    if (!(active >> l & 1)) continue;
    if (overflow >> l & 1) {
      out[l] = nearest(p[l], limit2[l], hint_count ? hints[0] : kNone);
      continue;
    }
    for (int c = 0; c < ncand[l]; ++c) {
      if (cand[l][c].d2 > thr_[l]) continue;
      const uint32_t i = cand[l][c].tri;
      const Triangle& t = tris_[i];
      const ClosestPoint cp = closest_on_triangle(p[l], t.a, t.b, t.c, t.degenerate);
      if (cp.dist2 < out[l].dist2 || (cp.dist2 == out[l].dist2 && out[l].triangle != kNone && i < out[l].triangle))
        out[l] = {cp.dist2, i, cp.point, cp.feature};
    }
  }
}

}  // namespace voxshell
