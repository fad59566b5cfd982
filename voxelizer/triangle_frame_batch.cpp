#include "voxelizer/triangle_frame_batch.h"

#include <cstddef>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace voxshell {

// GCC on x86-64, not under the sanitizers (as closest_triangle_block.cpp).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define VOXSHELL_HAVE_AVX512_FRAMES 1
#else
#define VOXSHELL_HAVE_AVX512_FRAMES 0
#endif

#if VOXSHELL_HAVE_AVX512_FRAMES
// GCC 12 takes the undefined source vector inside its own AVX-512 min, max and gather intrinsics for an
// uninitialised use.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace {

#define VOXSHELL_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline

// Field `offset` (bytes) of the eight frames whose addresses are in `ptrs`.
VOXSHELL_AVX512 __m512d field(__m512i ptrs, size_t offset) {
  return _mm512_i64gather_pd(ptrs, reinterpret_cast<const void*>(offset), 1);
}

// Segment distance: |q - t e|^2 with t = clamp(qe / e2, 0, 1) (0 for a zero-length edge).
VOXSHELL_AVX512 __m512d segment2(__m512d qx, __m512d qy, __m512d qz, __m512d ex, __m512d ey, __m512d ez,
                                 __m512d qe, __m512d e2) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __mmask8 positive = _mm512_cmp_pd_mask(e2, zero, _CMP_GT_OQ);
  __m512d t = _mm512_maskz_div_pd(positive, qe, e2);
  t = _mm512_min_pd(_mm512_max_pd(t, zero), one);
  const __m512d dx = _mm512_fnmadd_pd(t, ex, qx), dy = _mm512_fnmadd_pd(t, ey, qy),
                dz = _mm512_fnmadd_pd(t, ez, qz);
  return _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
}

__attribute__((target("avx512f,avx512dq,avx512vl"))) void batch_avx512(const TriangleFrame* const* frames, const uint32_t* x,
                                                             double y, double z, uint32_t n, double* d2) {
  static_assert(sizeof(TriangleFrame) == 128 && offsetof(TriangleFrame, inv_n2) == 120, "frame layout");
  const __m512d half = _mm512_set1_pd(0.5), vy = _mm512_set1_pd(y), vz = _mm512_set1_pd(z);
  for (uint32_t c = 0; c < n; c += 8) {
    const uint32_t lanes = n - c < 8 ? n - c : 8;
    const __mmask8 live = __mmask8((1u << lanes) - 1);
    // Lanes past the end repeat the first frame and point, and are not stored.
    const __m512i first = _mm512_set1_epi64(int64_t(reinterpret_cast<uintptr_t>(frames[c])));
    const __m512i ptrs = _mm512_mask_loadu_epi64(first, live, frames + c);
    const __m256i xi = _mm256_mask_loadu_epi32(_mm256_set1_epi32(int32_t(x[c])), live, x + c);
    const __m512d px = _mm512_add_pd(_mm512_cvtepu32_pd(xi), half);
    const __m512d apx = _mm512_sub_pd(px, field(ptrs, offsetof(TriangleFrame, a.x)));
    const __m512d apy = _mm512_sub_pd(vy, field(ptrs, offsetof(TriangleFrame, a.y)));
    const __m512d apz = _mm512_sub_pd(vz, field(ptrs, offsetof(TriangleFrame, a.z)));
    const __m512d abx = field(ptrs, offsetof(TriangleFrame, ab.x)), aby = field(ptrs, offsetof(TriangleFrame, ab.y)),
                  abz = field(ptrs, offsetof(TriangleFrame, ab.z));
    const __m512d acx = field(ptrs, offsetof(TriangleFrame, ac.x)), acy = field(ptrs, offsetof(TriangleFrame, ac.y)),
                  acz = field(ptrs, offsetof(TriangleFrame, ac.z));
    const __m512d ab2 = field(ptrs, offsetof(TriangleFrame, ab2)), ac2 = field(ptrs, offsetof(TriangleFrame, ac2)),
                  abac = field(ptrs, offsetof(TriangleFrame, abac)),
                  inv_n2 = field(ptrs, offsetof(TriangleFrame, inv_n2));
    const __m512d d1 = _mm512_fmadd_pd(abx, apx, _mm512_fmadd_pd(aby, apy, _mm512_mul_pd(abz, apz)));
    const __m512d d2v = _mm512_fmadd_pd(acx, apx, _mm512_fmadd_pd(acy, apy, _mm512_mul_pd(acz, apz)));
    const __m512d d3 = _mm512_sub_pd(d1, ab2), d4 = _mm512_sub_pd(d2v, abac);  // ab.bp, ac.bp
    const __m512d d5 = _mm512_sub_pd(d1, abac), d6 = _mm512_sub_pd(d2v, ac2);  // ab.cp, ac.cp
    // Barycentric signs of the projection (Ericson's va, vb, vc), all positive inside the face.
    const __m512d vc = _mm512_fmsub_pd(d1, d4, _mm512_mul_pd(d3, d2v));
    const __m512d vb = _mm512_fmsub_pd(d5, d2v, _mm512_mul_pd(d1, d6));
    const __m512d va = _mm512_fmsub_pd(d3, d6, _mm512_mul_pd(d5, d4));
    const __m512d zero = _mm512_setzero_pd();
    const __mmask8 face = _mm512_cmp_pd_mask(va, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(vb, zero, _CMP_GT_OQ) &
                          _mm512_cmp_pd_mask(vc, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(inv_n2, zero, _CMP_GT_OQ);
    // The edges AB, CA (from A) and BC (from B).
    const __m512d e_ab = segment2(apx, apy, apz, abx, aby, abz, d1, ab2);
    const __m512d e_ca = segment2(apx, apy, apz, acx, acy, acz, d2v, ac2);
    const __m512d bpx = _mm512_sub_pd(apx, abx), bpy = _mm512_sub_pd(apy, aby), bpz = _mm512_sub_pd(apz, abz);
    const __m512d bcx = _mm512_sub_pd(acx, abx), bcy = _mm512_sub_pd(acy, aby), bcz = _mm512_sub_pd(acz, abz);
    const __m512d bc2 = _mm512_fnmadd_pd(_mm512_set1_pd(2.0), abac, _mm512_add_pd(ab2, ac2));
    const __m512d e_bc = segment2(bpx, bpy, bpz, bcx, bcy, bcz, _mm512_sub_pd(d4, d3), bc2);
    __m512d best = _mm512_min_pd(e_ab, _mm512_min_pd(e_ca, e_bc));
    if (face) {
      const __m512d nx = field(ptrs, offsetof(TriangleFrame, n.x)), ny = field(ptrs, offsetof(TriangleFrame, n.y)),
                    nz = field(ptrs, offsetof(TriangleFrame, n.z));
      const __m512d h = _mm512_fmadd_pd(nx, apx, _mm512_fmadd_pd(ny, apy, _mm512_mul_pd(nz, apz)));
      best = _mm512_mask_mov_pd(best, face, _mm512_mul_pd(_mm512_mul_pd(h, h), inv_n2));
    }
    _mm512_mask_storeu_pd(d2 + c, live, best);
  }
}

}  // namespace
#pragma GCC diagnostic pop
#endif

bool frame_dist2_batch_avx512() {
#if VOXSHELL_HAVE_AVX512_FRAMES
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512vl");
  return yes;
#else
  return false;
#endif
}

void frame_dist2_batch(const TriangleFrame* const* frames, const uint32_t* x, double y, double z, uint32_t n,
                       double* d2) {
#if VOXSHELL_HAVE_AVX512_FRAMES
  if (frame_dist2_batch_avx512()) {
    batch_avx512(frames, x, y, z, n, d2);
    return;
  }
#endif
  for (uint32_t c = 0; c < n; ++c) d2[c] = frame_dist2(*frames[c], Vec3{x[c] + 0.5, y, z});
}

}  // namespace voxshell
