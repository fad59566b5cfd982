#include "voxelizer/triangle_frame_batch.h"

#include <cstddef>

#include "runtime/src/simd_dispatch.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace voxshell {

#if VOXSHELL_OFFLINE_SIMD
VOXSHELL_BEGIN_AVX512
// GCC 12 takes the undefined source vector inside its own AVX-512 min, max and gather intrinsics for an
// uninitialised use.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace {

// The field at byte `offset` of the eight records whose addresses are in `ptrs`.
inline __m512d field(__m512i ptrs, size_t offset) {
  return _mm512_i64gather_pd(ptrs, reinterpret_cast<const void*>(offset), 1);
}

inline __m512d dot3(__m512d ax, __m512d ay, __m512d az, __m512d bx, __m512d by, __m512d bz) {
  return _mm512_fmadd_pd(ax, bx, _mm512_fmadd_pd(ay, by, _mm512_mul_pd(az, bz)));
}

// Segment distance: |q - t e|^2 with t = clamp(qe / e2, 0, 1) (0 for a zero-length edge).
inline __m512d segment2(__m512d qx, __m512d qy, __m512d qz, __m512d ex, __m512d ey, __m512d ez, __m512d qe,
                        __m512d e2) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __mmask8 positive = _mm512_cmp_pd_mask(e2, zero, _CMP_GT_OQ);
  __m512d t = _mm512_maskz_div_pd(positive, qe, e2);
  t = _mm512_min_pd(_mm512_max_pd(t, zero), one);
  const __m512d dx = _mm512_fnmadd_pd(t, ex, qx), dy = _mm512_fnmadd_pd(t, ey, qy),
                dz = _mm512_fnmadd_pd(t, ez, qz);
  return _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
}

// Eight frames' squared distances (ap = p - a; ab, ac; their squares and product; 1 / |n|^2, or < 0 for no
// face); normal() gives n, asked only when some lane lies in its face.
template <class Normal>
inline __m512d lanes_dist2(__m512d apx, __m512d apy, __m512d apz, __m512d abx, __m512d aby, __m512d abz,
                           __m512d acx, __m512d acy, __m512d acz, __m512d ab2, __m512d ac2, __m512d abac,
                           __m512d inv_n2, Normal&& normal) {
  const __m512d d1 = dot3(abx, aby, abz, apx, apy, apz), d2 = dot3(acx, acy, acz, apx, apy, apz);
  const __m512d d3 = _mm512_sub_pd(d1, ab2), d4 = _mm512_sub_pd(d2, abac);  // ab.bp, ac.bp
  const __m512d d5 = _mm512_sub_pd(d1, abac), d6 = _mm512_sub_pd(d2, ac2);  // ab.cp, ac.cp
  // Barycentric signs of the projection (Ericson's va, vb, vc), all positive inside the face.
  const __m512d vc = _mm512_fmsub_pd(d1, d4, _mm512_mul_pd(d3, d2));
  const __m512d vb = _mm512_fmsub_pd(d5, d2, _mm512_mul_pd(d1, d6));
  const __m512d va = _mm512_fmsub_pd(d3, d6, _mm512_mul_pd(d5, d4));
  const __m512d zero = _mm512_setzero_pd();
  const __mmask8 face = _mm512_cmp_pd_mask(va, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(vb, zero, _CMP_GT_OQ) &
                        _mm512_cmp_pd_mask(vc, zero, _CMP_GT_OQ) &
                        _mm512_cmp_pd_mask(inv_n2, zero, _CMP_GT_OQ);
  // The edges AB, CA (from A) and BC (from B).
  const __m512d e_ab = segment2(apx, apy, apz, abx, aby, abz, d1, ab2);
  const __m512d e_ca = segment2(apx, apy, apz, acx, acy, acz, d2, ac2);
  const __m512d bpx = _mm512_sub_pd(apx, abx), bpy = _mm512_sub_pd(apy, aby), bpz = _mm512_sub_pd(apz, abz);
  const __m512d bcx = _mm512_sub_pd(acx, abx), bcy = _mm512_sub_pd(acy, aby), bcz = _mm512_sub_pd(acz, abz);
  const __m512d bc2 = _mm512_fnmadd_pd(_mm512_set1_pd(2.0), abac, _mm512_add_pd(ab2, ac2));
  const __m512d e_bc = segment2(bpx, bpy, bpz, bcx, bcy, bcz, _mm512_sub_pd(d4, d3), bc2);
  __m512d best = _mm512_min_pd(e_ab, _mm512_min_pd(e_ca, e_bc));
  if (face) {
    __m512d nx, ny, nz;
    normal(nx, ny, nz);
    const __m512d h = dot3(nx, ny, nz, apx, apy, apz);
    best = _mm512_mask_mov_pd(best, face, _mm512_mul_pd(_mm512_mul_pd(h, h), inv_n2));
  }
  return best;
}

__mmask8 live_lanes(uint32_t c, uint32_t n) {
  return __mmask8(n - c >= 8 ? 0xFF : (1u << (n - c)) - 1);
}

void frames_avx512(const TriangleFrame* const* frames, const uint32_t* x, double y, double z, uint32_t n,
                   double* d2) {
  static_assert(sizeof(TriangleFrame) == 128 && offsetof(TriangleFrame, inv_n2) == 120, "frame layout");
  const __m512d half = _mm512_set1_pd(0.5), vy = _mm512_set1_pd(y), vz = _mm512_set1_pd(z);
  for (uint32_t c = 0; c < n; c += 8) {
    const __mmask8 live = live_lanes(c, n);
    // Lanes past the end repeat the first frame and point, and are not stored.
    const __m512i first = _mm512_set1_epi64(int64_t(reinterpret_cast<uintptr_t>(frames[c])));
    const __m512i ptrs = _mm512_mask_loadu_epi64(first, live, frames + c);
    const __m256i xi = _mm256_mask_loadu_epi32(_mm256_set1_epi32(int32_t(x[c])), live, x + c);
    const __m512d px = _mm512_add_pd(_mm512_cvtepu32_pd(xi), half);
    auto at = [&](size_t offset) { return field(ptrs, offset); };
    const __m512d best =
        lanes_dist2(_mm512_sub_pd(px, at(offsetof(TriangleFrame, a.x))),
                    _mm512_sub_pd(vy, at(offsetof(TriangleFrame, a.y))),
                    _mm512_sub_pd(vz, at(offsetof(TriangleFrame, a.z))), at(offsetof(TriangleFrame, ab.x)),
                    at(offsetof(TriangleFrame, ab.y)), at(offsetof(TriangleFrame, ab.z)),
                    at(offsetof(TriangleFrame, ac.x)), at(offsetof(TriangleFrame, ac.y)),
                    at(offsetof(TriangleFrame, ac.z)), at(offsetof(TriangleFrame, ab2)),
                    at(offsetof(TriangleFrame, ac2)), at(offsetof(TriangleFrame, abac)),
                    at(offsetof(TriangleFrame, inv_n2)), [&](__m512d& nx, __m512d& ny, __m512d& nz) {
                      nx = at(offsetof(TriangleFrame, n.x)), ny = at(offsetof(TriangleFrame, n.y));
                      nz = at(offsetof(TriangleFrame, n.z));
                    });
    _mm512_mask_storeu_pd(d2 + c, live, best);
  }
}

}  // namespace
#pragma GCC diagnostic pop
VOXSHELL_END_TARGET
#endif

bool frame_dist2_batch_avx512() {
#if VOXSHELL_OFFLINE_SIMD
  return simd::avx512();
#else
  return false;
#endif
}

void frame_dist2_batch(const TriangleFrame* const* frames, const uint32_t* x, double y, double z, uint32_t n,
                       double* d2) {
#if VOXSHELL_OFFLINE_SIMD
  if (frame_dist2_batch_avx512()) {
    frames_avx512(frames, x, y, z, n, d2);
    return;
  }
#endif
  for (uint32_t c = 0; c < n; ++c) d2[c] = frame_dist2(*frames[c], Vec3{x[c] + 0.5, y, z});
}

}  // namespace voxshell
