// Nearest triangles for a block of up to sixteen points (a 4x2x2 group of voxel centers) in one traversal of
// the 4-wide BVH, with the point-triangle distances of all the points computed at once in float SIMD (sixteen
// lanes with AVX-512, else two traversals of eight) and then confirmed in double. The idea of tracing
// coherent queries together follows Wald, Slusallek, Benthin and Wagner, "Interactive rendering with coherent
// ray tracing" (2001); the float filter with a proven error margin followed by an exact recomputation is the
// usual filtered-predicate pattern (Shewchuk 1997), applied to distances.
//
// Float pass: for each point, the triangle distances are evaluated in float and the best is tracked; every
// triangle whose float distance is within 2M of the point's best so far is kept as a candidate. M is 2^-16 of
// the largest coordinate magnitude, at least 16 times the float error (below 2^-20 of it: coordinates are
// rounded to float once, and every later operation works on differences; the plane formula is used only at
// least 2^-19 of it inside every edge, and where the two formulas meet they agree to that). Every float
// distance is thus within M of the true one, on slivers too (aspect ratio 1e8: without the 2^-19, a point on
// the line of a sliver's two long edges, far beyond it, would read as inside). The truly nearest triangle is
// always kept: its float distance is at most its true distance + M, which is at most the best float distance
// + 2M. Double pass: the candidates that are still within 2M of the final best are evaluated with
// closest_on_triangle() in double, so results are bit-identical to a brute-force search in double. A point
// with too many candidates (many triangles at nearly the same distance, as at the center of a sphere) falls
// back to the scalar query.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

#include "runtime/src/simd_dispatch.h"
#include "voxelizer/bvh4_traversal.h"
#include "voxelizer/closest_triangle_bvh.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

// The kernel is written once (closest_triangle_lanes.inc) over an Ops type that holds the lane type and its
// operations, and included twice: with eight lanes of GCC vectors, compiled for AVX2 and for baseline x86-64
// by target_clones; and with sixteen lanes of AVX-512 intrinsics (mask registers for the comparisons, which
// GCC's 64-byte generic vectors would do one lane at a time), in a region compiled for AVX-512 and used only
// on a CPU that has it. The helpers take and return 32-byte vectors; they are always inlined, so the ABI note
// does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
// GCC 12 reports the intrinsics' own _mm512_undefined_ps() placeholders as maybe uninitialised.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#define VOXSHELL_INLINE inline __attribute__((always_inline))

namespace voxshell {

// The tree's private parts, for the kernels.
struct TriangleBvh::BlockAccess {
  static constexpr uint32_t kLeafBit = TriangleBvh::kLeafBit;
  static const std::vector<TriF>& tri_f(const TriangleBvh& b) { return b.tri_f_; }
  static const std::vector<Node4>& nodes(const TriangleBvh& b) { return b.nodes_; }
  static const std::vector<Leaf4>& leaves(const TriangleBvh& b) { return b.leaves_; }
  static double extent(const TriangleBvh& b) { return b.extent_; }
};

namespace {

float round_up_f(double x) {
  float f = float(x);
  return double(f) < x ? std::nextafter(f, FLT_MAX) : f;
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
    for (int a = 0; a < 3; ++a) f.center[a] = float(c[a]);
    f.radius = round_up_f(std::sqrt(std::max({norm2(t.a - c), norm2(t.b - c), norm2(t.c - c)})));
  }
}

namespace lanes8 {
namespace {
using A = TriangleBvh::BlockAccess;
// Eight lanes of GCC vectors; comparisons give lanes of all ones or zero.
struct Ops {
  static constexpr int W = 8;
  typedef float F __attribute__((vector_size(32)));
  typedef int32_t M __attribute__((vector_size(32)));
  static VOXSHELL_INLINE F load(const float* p) {
    F v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static VOXSHELL_INLINE void store(float* p, const F& v) { std::memcpy(p, &v, sizeof v); }
  static VOXSHELL_INLINE F splat(float x) { return F{x, x, x, x, x, x, x, x}; }
  // Compare-and-pick forms: min / max instructions.
  static VOXSHELL_INLINE F min(const F& a, const F& b) { return a < b ? a : b; }
  static VOXSHELL_INLINE F max(const F& a, const F& b) { return a > b ? a : b; }
  static VOXSHELL_INLINE M le(const F& a, const F& b) { return a <= b; }
  static VOXSHELL_INLINE M lt(const F& a, const F& b) { return a < b; }
  static VOXSHELL_INLINE M ge(const F& a, const F& b) { return a >= b; }
  static VOXSHELL_INLINE M both(const M& a, const M& b) { return a & b; }
  static VOXSHELL_INLINE bool any(const M& m) {
    uint64_t w[4];
    std::memcpy(w, &m, sizeof w);
    return (w[0] | w[1] | w[2] | w[3]) != 0;
  }
  static VOXSHELL_INLINE bool lane(const M& m, int l) { return m[l] != 0; }
  static VOXSHELL_INLINE F select(const M& m, const F& a, const F& b) { return m ? a : b; }
};
#include "voxelizer/closest_triangle_lanes.inc"
}  // namespace
}  // namespace lanes8

#if VOXSHELL_OFFLINE_SIMD
VOXSHELL_BEGIN_AVX512
namespace lanes16 {
namespace {
using A = TriangleBvh::BlockAccess;
// Sixteen lanes of AVX-512; comparisons give a mask register.
struct Ops {
  static constexpr int W = 16;
  typedef __m512 F;
  typedef __mmask16 M;
  static VOXSHELL_INLINE F load(const float* p) { return _mm512_loadu_ps(p); }
  static VOXSHELL_INLINE void store(float* p, const F& v) { _mm512_storeu_ps(p, v); }
  static VOXSHELL_INLINE F splat(float x) { return _mm512_set1_ps(x); }
  static VOXSHELL_INLINE F min(const F& a, const F& b) { return _mm512_min_ps(a, b); }
  static VOXSHELL_INLINE F max(const F& a, const F& b) { return _mm512_max_ps(a, b); }
  static VOXSHELL_INLINE M le(const F& a, const F& b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
  static VOXSHELL_INLINE M lt(const F& a, const F& b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
  static VOXSHELL_INLINE M ge(const F& a, const F& b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
  static VOXSHELL_INLINE M both(M a, M b) { return M(a & b); }
  static VOXSHELL_INLINE bool any(M m) { return m != 0; }
  static VOXSHELL_INLINE bool lane(M m, int l) { return (m >> l) & 1; }
  static VOXSHELL_INLINE F select(M m, const F& a, const F& b) { return _mm512_mask_blend_ps(m, b, a); }
};
#include "voxelizer/closest_triangle_lanes.inc"
}  // namespace
}  // namespace lanes16
VOXSHELL_END_TARGET
#endif

// The kernels for each ISA: eight lanes with AVX2 (or SSE2), sixteen with AVX-512.
VOXSHELL_AVX2_CLONES
void TriangleBvh::nearest_lanes8(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                                 int hint_count, Hit* out) const {
  lanes8::nearest_lanes(*this, p, active, limit2, hints, hint_count, out);
}

#if VOXSHELL_OFFLINE_SIMD
VOXSHELL_TARGET_AVX512 void TriangleBvh::nearest_lanes16(const Vec3* p, uint32_t active, const double* limit2,
                                                         const uint32_t* hints, int hint_count,
                                                         Hit* out) const {
  lanes16::nearest_lanes(*this, p, active, limit2, hints, hint_count, out);
}
#endif

bool TriangleBvh::block_avx512() {
#if VOXSHELL_OFFLINE_SIMD
  return simd::avx512();
#else
  return false;
#endif
}

void TriangleBvh::nearest_block(const Vec3* p, uint32_t active, const double* limit2, const uint32_t* hints,
                                int hint_count, Hit* out, int lanes) const {
  active &= 0xFFFFu;
#if VOXSHELL_OFFLINE_SIMD
  if (lanes != 8 && block_avx512() && (active >> 8)) {
    nearest_lanes16(p, active, limit2, hints, hint_count, out);
    return;
  }
#else
  (void)lanes;
#endif
  nearest_lanes8(p, active & 0xFFu, limit2, hints, hint_count, out);
  if (active >> 8) nearest_lanes8(p + 8, active >> 8, limit2 + 8, hints, hint_count, out + 8);
}

}  // namespace voxshell
