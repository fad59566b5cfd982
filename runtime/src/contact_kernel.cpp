// Per-point VPS depths and force sums over a range of shell points (contact_kernel.h): McNeely, Puterbaugh
// and Troy (1999) with the tangent-plane depth, or trilinear depth. The AVX-512 form takes the points from
// the file's interleaved layout (16 triples transposed in registers, two permutes per coordinate) or from the
// shell's compact 16-bit blocks, reads the voxmap with masked gathers for a span of points before the
// arithmetic on them, and accumulates in float per lane, flushed into double every 512 points.
#include "contact_kernel.h"

#include <cmath>
#include <cstring>

#include "brick_layout.h"
#include "simd_dispatch.h"

#if VOXSHELL_X86_SIMD
// GCC 12 warns about the _mm512_undefined_* placeholders inside its own intrinsics (a known false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#endif

namespace voxshell::detail {

void contact_range_scalar(const ContactFrame& F, const vs_pointshell& shell, uint32_t first, uint32_t count,
                          ContactSums& S) {
  const float* points = shell.points;
  const float* normals = shell.normals;
  const vs_voxmap& m = *F.map;

  const double h = m.voxel_size;
  const uint64_t stride[3] = {1, m.dims[0], uint64_t(m.dims[0]) * m.dims[1]};
  for (uint32_t visit = 0; visit < count; ++visit) {
    const uint32_t i = F.reverse ? first + count - 1 - visit : first + visit;
    const float* P = points + 3 * uint64_t(i);
    const float* N = normals + 3 * uint64_t(i);
    const double q[3] = {P[0] - F.c_local[0], P[1] - F.c_local[1], P[2] - F.c_local[2]};
    const double nl[3] = {N[0], N[1], N[2]};
    double u[3];
    for (int a = 0; a < 3; ++a) u[a] = F.A[a][0] * q[0] + F.A[a][1] * q[1] + F.A[a][2] * q[2] + F.b[a];
    double d;
    if (F.trilinear) {
      // Between voxel centers, clamped to the outermost centers; the far exterior outside the grid.
      uint64_t base = 0, step[3];
      double t[3];
      bool in = true;
      for (int a = 0; a < 3; ++a) {
        if (!(u[a] >= 0.0 && u[a] <= double(m.dims[a]))) in = false;
        const uint32_t n = m.dims[a];
        double c = u[a] - 0.5;
        c = c < 0 ? 0 : (c > double(n - 1) ? double(n - 1) : c);
        uint32_t f = in ? uint32_t(c) : 0;
        if (f + 1 >= n) f = n > 1 ? n - 2 : 0;
        t[a] = c - double(f);
        base += f * stride[a];
        step[a] = n > 1 ? stride[a] : 0;
      }
      if (!in) continue;
      const double v000 = stored_value(m, base), v100 = stored_value(m, base + step[0]),
                   v010 = stored_value(m, base + step[1]), v110 = stored_value(m, base + step[0] + step[1]),
                   v001 = stored_value(m, base + step[2]), v101 = stored_value(m, base + step[0] + step[2]),
                   v011 = stored_value(m, base + step[1] + step[2]),
                   v111 = stored_value(m, base + step[0] + step[1] + step[2]);
      const double x00 = v000 + (v100 - v000) * t[0], x10 = v010 + (v110 - v010) * t[0];
      const double x01 = v001 + (v101 - v001) * t[0], x11 = v011 + (v111 - v011) * t[0];
      const double y0 = x00 + (x10 - x00) * t[1], y1 = x01 + (x11 - x01) * t[1];
      d = y0 + (y1 - y0) * t[2];
      if (!(d > F.far)) continue;
    } else {
      uint64_t index = 0;
      uint32_t ijk[3];
      bool in = true;
      for (int a = 0; a < 3; ++a) {
        if (!(u[a] >= 0 && u[a] < double(m.dims[a]))) {  // also false for NaN
          in = false;
          break;
        }
        ijk[a] = uint32_t(u[a]);
        index += ijk[a] * stride[a];
      }
      if (!in) continue;
      const float v = stored_value(m, index);
      if (!(v > F.far)) continue;
      // Plane through the voxel center with the point's normal: d = v + (c - p) . n, n = R N.
      d = v;
      for (int a = 0; a < 3; ++a) {
        const double n = F.R[a][0] * nl[0] + F.R[a][1] * nl[1] + F.R[a][2] * nl[2];
        d += (ijk[a] + 0.5 - u[a]) * h * n;
      }
    }
    ++S.evaluated;
    if (!(d > 0)) continue;
    ++S.contacts;
    if (d > S.max_depth) S.max_depth = d;
    for (int a = 0; a < 3; ++a) S.dn[a] += d * nl[a];
    S.dqn[0] += d * (q[1] * nl[2] - q[2] * nl[1]);
    S.dqn[1] += d * (q[2] * nl[0] - q[0] * nl[2]);
    S.dqn[2] += d * (q[0] * nl[1] - q[1] * nl[0]);
  }
}

void contact_point_weighted(const ContactFrame& F, const vs_pointshell& shell, uint32_t i, double weight,
                            ContactSums& S) {
  ContactSums one;
  contact_range_scalar(F, shell, i, 1, one);
  for (int a = 0; a < 3; ++a) S.dn[a] += weight * one.dn[a], S.dqn[a] += weight * one.dqn[a];
  if (one.max_depth > S.max_depth) S.max_depth = one.max_depth;
  S.contacts += one.contacts ? uint32_t(weight) : 0;
  S.evaluated += one.evaluated;
}

#if VOXSHELL_X86_SIMD
namespace {

#define VS_INLINE inline __attribute__((always_inline))

// Lane i of coordinate comp of 16 interleaved xyz triples held in registers a (floats 0..15), b (16..31) and
// c (32..47): a first permute picks from a and b, a second one from that and c.
struct TransposeIndex {
  int32_t first[3][16], second[3][16];
};
constexpr TransposeIndex make_transpose_index() {
  TransposeIndex t{};
  for (int comp = 0; comp < 3; ++comp)
    for (int i = 0; i < 16; ++i) {
      const int g = 3 * i + comp;
      t.first[comp][i] = g < 32 ? g : 0;
      t.second[comp][i] = g < 32 ? i : 16 + (g - 32);
    }
  return t;
}
alignas(64) constexpr TransposeIndex kTranspose = make_transpose_index();

struct Transpose {
  __m512i first[3], second[3];
};
VOXSHELL_TARGET_AVX512 VS_INLINE Transpose load_transpose() {
  Transpose t;
  for (int comp = 0; comp < 3; ++comp) {
    t.first[comp] = _mm512_loadu_si512(kTranspose.first[comp]);
    t.second[comp] = _mm512_loadu_si512(kTranspose.second[comp]);
  }
  return t;
}

// The lowest min(k, 16) bits.
inline __mmask16 first_bits(uint32_t k) {
  return __mmask16(k >= 16 ? 0xFFFFu : (1u << k) - 1);
}

// 16 triples from p (n of them valid, the rest zero) as three registers.
VOXSHELL_TARGET_AVX512 VS_INLINE void load16(const float* p, uint32_t n, const Transpose& t, __m512& x,
                                             __m512& y, __m512& z) {
  __m512 a, b, c;
  if (n == 16) {
    a = _mm512_loadu_ps(p), b = _mm512_loadu_ps(p + 16), c = _mm512_loadu_ps(p + 32);
  } else {
    const uint32_t f = 3 * n;  // floats present
    a = _mm512_maskz_loadu_ps(first_bits(f), p),
    b = _mm512_maskz_loadu_ps(first_bits(f > 16 ? f - 16 : 0), p + 16);
    c = _mm512_maskz_loadu_ps(first_bits(f > 32 ? f - 32 : 0), p + 32);
  }
  x = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, t.first[0], b), t.second[0], c);
  y = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, t.first[1], b), t.second[1], c);
  z = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, t.first[2], b), t.second[2], c);
}

VOXSHELL_TARGET_AVX512 VS_INLINE __m512 lerp(__m512 a0, __m512 a1, __m512 w) {
  return _mm512_fmadd_ps(_mm512_sub_ps(a1, a0), w, a0);
}

VOXSHELL_TARGET_AVX512 VS_INLINE double hsum(__m512 v) {
  const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
  const __m512d hi = _mm512_cvtps_pd(_mm512_extractf32x8_ps(v, 1));
  return _mm512_reduce_add_pd(_mm512_add_pd(lo, hi));
}

// Stored values at idx (mask k): f32 directly; i16 as the upper half of the 32 bits at idx - 1 (so that no
// read passes the end of the array), voxel 0 from `v0`.
VOXSHELL_TARGET_AVX512 VS_INLINE __m512 gather(const unsigned char* values, bool f32, float scale, float v0,
                                               __mmask16 k, __m512i idx) {
  if (f32) return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), k, idx, values, 4);
  const __mmask16 zero = _mm512_mask_cmpeq_epi32_mask(k, idx, _mm512_setzero_si512());
  const __m512i raw = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), __mmask16(k & ~zero),
                                                  _mm512_sub_epi32(idx, _mm512_set1_epi32(1)), values, 2);
  const __m512 v = _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_srai_epi32(raw, 16)), _mm512_set1_ps(scale));
  return _mm512_mask_mov_ps(v, zero, _mm512_set1_ps(v0));
}

// Everything a range needs that depends only on the frame and the voxmap, broadcast once.
struct Consts {
  const unsigned char* values;
  bool f32;
  float scale, v0;
  __m512 A[3][3], R[3][3], b[3], cl[3], dimf[3], dim_max[3], h, half, zero, far;
  __m512i dimi[3], dim_last[3], floor_max[3], vsy, vsz;
  int32_t stx, sty, stz;
  // The bricks: a voxel's slot (brick_slot()) is the sum of one term per coordinate x, that term
  // (x >> 4) * bstride + blow[x & 15]. Int16 bricks are read in their codes (value / bricks_scale).
  __m512i blow[3], bstride[3];
  // Nearest mode's form of the same sum, without 32-bit multiplies (two micro-ops each, on the ports the
  // rest of the kernel is bound by): x >> 4 plus one vpmaddwd of the 16-bit pair (y >> 4, z >> 4) with
  // tile_yz, all in tiles, shifted left by tile_bits, plus the three table terms. Bricks are attached only
  // where the strides fit 16 bits (bricks_indexable()).
  __m512i tile_yz;
  int tile_bits;
  const char* bricks;  // int16 ones: 2 bytes before their first value (each read takes the upper half)
};

// nscale: the unit of the normals the kernel is given (1 / 32767 for the blocks' 16-bit ones), folded into R.
// codes: values are read as int16 bricks' codes, so the voxel size and the far exterior are given in them.
VOXSHELL_TARGET_AVX512 VS_INLINE void make_consts(const ContactFrame& F, double nscale, bool codes,
                                                  Consts& c) {
  const vs_voxmap& m = *F.map;
  c.values = m.values;
  c.f32 = m.encoding == VS_ENCODING_F32;
  c.scale = float(m.value_scale);
  c.v0 = stored_value(m, 0);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k)
      c.A[r][k] = _mm512_set1_ps(float(F.A[r][k])), c.R[r][k] = _mm512_set1_ps(float(F.R[r][k] * nscale));
    c.b[r] = _mm512_set1_ps(float(F.b[r]));
    c.cl[r] = _mm512_set1_ps(float(F.c_local[r]));
    c.dimf[r] = _mm512_set1_ps(float(m.dims[r]));
    c.dim_max[r] = _mm512_set1_ps(float(m.dims[r] - 1));
    c.dimi[r] = _mm512_set1_epi32(int(m.dims[r]));
    c.floor_max[r] = _mm512_set1_epi32(m.dims[r] > 1 ? int(m.dims[r]) - 2 : 0);
  }
  const int32_t sy = int32_t(m.dims[0]), sz = int32_t(m.dims[0] * m.dims[1]);
  c.vsy = _mm512_set1_epi32(sy), c.vsz = _mm512_set1_epi32(sz);
  c.stx = m.dims[0] > 1 ? 1 : 0, c.sty = m.dims[1] > 1 ? sy : 0, c.stz = m.dims[2] > 1 ? sz : 0;
  c.h = _mm512_set1_ps(float(codes ? m.voxel_size / m.bricks_scale : m.voxel_size));
  c.half = _mm512_set1_ps(0.5f), c.zero = _mm512_setzero_ps();
  c.far = _mm512_set1_ps(codes ? float(far_code(m, m.bricks_scale)) : float(F.far));
  for (int r = 0; r < 3; ++r) c.dim_last[r] = _mm512_set1_epi32(int(m.dims[r]) - 1);
  c.bricks = nullptr;
  if (!m.bricks) return;
  c.bricks = static_cast<const char*>(m.bricks) - (m.bricks_encoding == VS_ENCODING_I16 ? 2 : 0);
  // The terms from brick_slot() itself; their sum stays below 2^31 (bricks_indexable()), and a stride that
  // would not fit only ever multiplies zero (a grid of at most 16 voxels along that axis).
  uint64_t n[3];
  brick_counts(m, m.bricks_encoding, n);
  const int rb = brick_row_bits(m.bricks_encoding);
  alignas(64) int32_t low[3][16];
  for (uint32_t v = 0; v < 16; ++v) {
    low[0][v] = int32_t(brick_slot(n, rb, v, 0, 0));
    low[1][v] = int32_t(brick_slot(n, rb, 0, v, 0));
    low[2][v] = int32_t(brick_slot(n, rb, 0, 0, v));
  }
  const uint64_t stride[3] = {brick_slot(n, rb, 16, 0, 0), brick_slot(n, rb, 0, 16, 0),
                              brick_slot(n, rb, 0, 0, 16)};
  for (int r = 0; r < 3; ++r) {
    c.blow[r] = _mm512_load_si512(low[r]);
    c.bstride[r] = _mm512_set1_epi32(stride[r] < (uint64_t(1) << 31) ? int32_t(stride[r]) : 0);
  }
  // One tile along x is 2^tile_bits values; y's and z's strides are whole tiles (an unused one, along an
  // axis of at most 16 voxels, only ever multiplies zero).
  c.tile_bits = 9 + rb;
  const uint32_t ty = uint32_t(stride[1] >> c.tile_bits) & 0xFFFF,
                 tz = uint32_t(stride[2] >> c.tile_bits) & 0xFFFF;
  c.tile_yz = _mm512_set1_epi32(int32_t(ty | (tz << 16)));
}

// Where the voxmap's values come from: its plain layout, or its bricks of floats or of int16
// (vs_voxmap_attach_bricks), known at compile time (the reads' width, the values' units).
enum Layout { kPlain, kBricksF32, kBricksI16 };

// Coordinate x's term of the voxels' slots in the bricks, axis a (see Consts).
VOXSHELL_TARGET_AVX512 VS_INLINE __m512i brick_term(const Consts& c, int a, __m512i x) {
  return _mm512_add_epi32(_mm512_mullo_epi32(_mm512_srli_epi32(x, 4), c.bstride[a]),
                          _mm512_permutexvar_epi32(x, c.blow[a]));
}

// The values at slots idx of the bricks, floats or int16 bricks' codes; in the lanes outside `in`, `none`
// (f32) or -32768, below any code of the far exterior.
template <Layout kLayout>
VOXSHELL_TARGET_AVX512 VS_INLINE __m512 brick_gather(const Consts& c, __m512i idx, __mmask16 in,
                                                     __m512 none) {
  if (kLayout == kBricksF32) return _mm512_mask_i32gather_ps(none, in, idx, c.bricks, 4);
  // The int16 at idx as the upper half of the 32 bits that end there: one shift extends its sign.
  const __m512i raw = _mm512_mask_i32gather_epi32(_mm512_set1_epi32(INT32_MIN), in, idx, c.bricks, 2);
  return _mm512_cvtepi32_ps(_mm512_srai_epi32(raw, 16));
}

// Pass 1 of a block, 16 points (q = P - C local): their grid coordinates u, and what the voxmap gives them:
// nearest, the value of the voxel; trilinear, the interpolated depth; -inf where a point is not read (invalid
// lane, outside the grid).
template <bool kTrilinear, Layout kLayout>
VOXSHELL_TARGET_AVX512 VS_INLINE __m512 lookup16(const Consts& c, const __m512 q[3], __mmask16 valid,
                                                 __m512 u[3]) {
  for (int a = 0; a < 3; ++a)
    u[a] = _mm512_fmadd_ps(c.A[a][0], q[0],
                           _mm512_fmadd_ps(c.A[a][1], q[1], _mm512_fmadd_ps(c.A[a][2], q[2], c.b[a])));
  const __m512 none = _mm512_set1_ps(-HUGE_VALF);
  __mmask16 in = valid;
  if (kTrilinear) {
    __m512i fi[3];
    __m512 t[3];
    for (int a = 0; a < 3; ++a) {
      in &= _mm512_cmp_ps_mask(u[a], c.zero, _CMP_GE_OQ) & _mm512_cmp_ps_mask(u[a], c.dimf[a], _CMP_LE_OQ);
      const __m512 cc = _mm512_min_ps(_mm512_max_ps(_mm512_sub_ps(u[a], c.half), c.zero), c.dim_max[a]);
      fi[a] = _mm512_min_epi32(_mm512_cvttps_epi32(cc), c.floor_max[a]);
      t[a] = _mm512_sub_ps(cc, _mm512_cvtepi32_ps(fi[a]));
    }
    __m512 v000, v100, v010, v110, v001, v101, v011, v111;
    if (kLayout != kPlain) {
      __m512i hi[3];
      for (int a = 0; a < 3; ++a)
        hi[a] = _mm512_min_epi32(_mm512_add_epi32(fi[a], _mm512_set1_epi32(1)), c.dim_last[a]);
      // Each axis's terms for the lower and the upper corner, once; the corners are their sums.
      __m512i lo_t[3], hi_t[3];
      for (int a = 0; a < 3; ++a) lo_t[a] = brick_term(c, a, fi[a]), hi_t[a] = brick_term(c, a, hi[a]);
      const __m512i y0z0 = _mm512_add_epi32(lo_t[1], lo_t[2]), y1z0 = _mm512_add_epi32(hi_t[1], lo_t[2]);
      const __m512i y0z1 = _mm512_add_epi32(lo_t[1], hi_t[2]), y1z1 = _mm512_add_epi32(hi_t[1], hi_t[2]);
#define VS_BR(x, yz) brick_gather<kLayout>(c, _mm512_add_epi32(x, yz), in, c.zero)
      v000 = VS_BR(lo_t[0], y0z0), v100 = VS_BR(hi_t[0], y0z0);
      v010 = VS_BR(lo_t[0], y1z0), v110 = VS_BR(hi_t[0], y1z0);
      v001 = VS_BR(lo_t[0], y0z1), v101 = VS_BR(hi_t[0], y0z1);
      v011 = VS_BR(lo_t[0], y1z1), v111 = VS_BR(hi_t[0], y1z1);
#undef VS_BR
    } else {
      const __m512i base = _mm512_add_epi32(
          fi[0], _mm512_add_epi32(_mm512_mullo_epi32(fi[1], c.vsy), _mm512_mullo_epi32(fi[2], c.vsz)));
#define VS_AT(off) gather(c.values, c.f32, c.scale, c.v0, in, _mm512_add_epi32(base, _mm512_set1_epi32(off)))
      v000 = VS_AT(0), v100 = VS_AT(c.stx), v010 = VS_AT(c.sty), v110 = VS_AT(c.stx + c.sty);
      v001 = VS_AT(c.stz), v101 = VS_AT(c.stx + c.stz), v011 = VS_AT(c.sty + c.stz);
      v111 = VS_AT(c.stx + c.sty + c.stz);
#undef VS_AT
    }
    const __m512 x00 = lerp(v000, v100, t[0]), x10 = lerp(v010, v110, t[0]);
    const __m512 x01 = lerp(v001, v101, t[0]), x11 = lerp(v011, v111, t[0]);
    return _mm512_mask_mov_ps(none, in, lerp(lerp(x00, x10, t[1]), lerp(x01, x11, t[1]), t[2]));
  }
  __m512i ii[3];
  for (int a = 0; a < 3; ++a) {
    // floor(u) as an unsigned index: negative, too large and NaN all fail the one compare.
    ii[a] = _mm512_cvt_roundps_epi32(u[a], _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    in &= _mm512_cmplt_epu32_mask(ii[a], c.dimi[a]);
  }
  if (kLayout != kPlain) {
    // (y >> 4) in the low 16 bits, (z >> 4) in the high ones (lanes outside the grid are masked off).
    const __m512i yz =
        _mm512_ternarylogic_epi32(_mm512_srli_epi32(ii[1], 4), _mm512_slli_epi32(ii[2], 12),
                                  _mm512_set1_epi32(int32_t(0xFFFF0000u)), 0xF8);  // a | (b & c)
    const __m512i tiles = _mm512_add_epi32(_mm512_srli_epi32(ii[0], 4), _mm512_madd_epi16(yz, c.tile_yz));
    const __m512i idx = _mm512_add_epi32(
        _mm512_add_epi32(_mm512_slli_epi32(tiles, c.tile_bits), _mm512_permutexvar_epi32(ii[0], c.blow[0])),
        _mm512_add_epi32(_mm512_permutexvar_epi32(ii[1], c.blow[1]),
                         _mm512_permutexvar_epi32(ii[2], c.blow[2])));
    return brick_gather<kLayout>(c, idx, in, none);
  }
  const __m512i idx = _mm512_add_epi32(
      ii[0], _mm512_add_epi32(_mm512_mullo_epi32(ii[1], c.vsy), _mm512_mullo_epi32(ii[2], c.vsz)));
  return _mm512_mask_mov_ps(none, in, gather(c.values, c.f32, c.scale, c.v0, in, idx));
}

// Pass 2, nearest: the depth at the points from their voxels' value v (n the local normal):
// d = v + h sum_a ((i_a + 0.5) - u_a) (R N)_a, where u_a - i_a is u_a's fraction (exact in float).
VOXSHELL_TARGET_AVX512 VS_INLINE __m512 plane16(const Consts& c, __m512 v, const __m512 u[3],
                                                const __m512 n[3]) {
  __m512 plane = c.zero;
  for (int a = 0; a < 3; ++a) {
    const __m512 na =
        _mm512_fmadd_ps(c.R[a][0], n[0], _mm512_fmadd_ps(c.R[a][1], n[1], _mm512_mul_ps(c.R[a][2], n[2])));
    const __m512 frac = _mm512_reduce_ps(u[a], _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    plane = _mm512_fmadd_ps(_mm512_sub_ps(c.half, frac), na, plane);
  }
  return _mm512_fmadd_ps(plane, c.h, v);
}

// Float sums per lane, flushed into the double sums after every span (512 points), times the units of the
// depths (dunit: bricks_scale when they are int16 bricks' codes) and of the normals (nscale, make_consts()).
struct Acc {
  __m512 dn[3], dq[3], maxd;
  __m512i contacts, evaluated;  // per lane
  double dunit = 1, unit = 1;   // unit = dunit * nscale
};

VOXSHELL_TARGET_AVX512 VS_INLINE void flush(Acc& acc, ContactSums& S) {
  for (int a = 0; a < 3; ++a) {
    S.dn[a] += acc.unit * hsum(acc.dn[a]), S.dqn[a] += acc.unit * hsum(acc.dq[a]);
    acc.dn[a] = _mm512_setzero_ps(), acc.dq[a] = _mm512_setzero_ps();
  }
}

VOXSHELL_TARGET_AVX512 VS_INLINE void start(Acc& acc) {
  for (int a = 0; a < 3; ++a) acc.dn[a] = _mm512_setzero_ps(), acc.dq[a] = _mm512_setzero_ps();
  acc.maxd = _mm512_setzero_ps();
  acc.contacts = acc.evaluated = _mm512_setzero_si512();
}

VOXSHELL_TARGET_AVX512 VS_INLINE void finish(Acc& acc, ContactSums& S) {
  flush(acc, S);
  S.contacts += uint32_t(_mm512_reduce_add_epi32(acc.contacts));
  S.evaluated += uint32_t(_mm512_reduce_add_epi32(acc.evaluated));
  const double md = acc.dunit * _mm512_reduce_max_ps(acc.maxd);
  if (md > S.max_depth) S.max_depth = md;
}

// The points with depth > 0 add d N and d (q x N).
VOXSHELL_TARGET_AVX512 VS_INLINE void add16(Acc& acc, __m512 d, __mmask16 ok, const __m512 q[3],
                                            const __m512 n[3]) {
  const __m512i minus_one = _mm512_set1_epi32(-1);
  acc.evaluated = _mm512_mask_sub_epi32(acc.evaluated, ok, acc.evaluated, minus_one);
  const __mmask16 hit = ok & _mm512_cmp_ps_mask(d, _mm512_setzero_ps(), _CMP_GT_OQ);
  if (!hit) return;
  acc.contacts = _mm512_mask_sub_epi32(acc.contacts, hit, acc.contacts, minus_one);
  // Merge-masked: the lanes outside `hit` keep their sums (one micro-op less than zeroing d first).
  acc.maxd = _mm512_mask_max_ps(acc.maxd, hit, acc.maxd, d);
  for (int a = 0; a < 3; ++a) acc.dn[a] = _mm512_mask3_fmadd_ps(d, n[a], acc.dn[a], hit);
  const __m512 cx = _mm512_fmsub_ps(q[1], n[2], _mm512_mul_ps(q[2], n[1]));
  const __m512 cy = _mm512_fmsub_ps(q[2], n[0], _mm512_mul_ps(q[0], n[2]));
  const __m512 cz = _mm512_fmsub_ps(q[0], n[1], _mm512_mul_ps(q[1], n[0]));
  acc.dq[0] = _mm512_mask3_fmadd_ps(d, cx, acc.dq[0], hit);
  acc.dq[1] = _mm512_mask3_fmadd_ps(d, cy, acc.dq[1], hit);
  acc.dq[2] = _mm512_mask3_fmadd_ps(d, cz, acc.dq[2], hit);
}

// One range, in spans of kSpan points and steps of 16: from the file's interleaved layout, transposed in
// registers, or (kBlocks) from the attached compact layout (vs_pointshell_attach_blocks: 16-bit q and N, one
// block a step, the lanes outside [first, first + count) masked off). Pass 1 reads the voxmap for the whole
// span, pass 2 turns the values into forces: with the voxel reads of a span close together in the
// instruction stream, many more of their cache misses are in flight at once than if every read were followed
// by the arithmetic that uses it (the reads of a large grid mostly miss the second-level cache).
constexpr uint32_t kSpan = 512;  // 256 took 2-4 % longer; 1024 no less than 512

VOXSHELL_TARGET_AVX512 VS_INLINE __m512 load_i16(const int16_t* p) {
  return _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))));
}

template <bool kTrilinear, Layout kLayout, bool kBlocks>
VOXSHELL_TARGET_AVX512 void range_t(const ContactFrame& F, const vs_pointshell& shell, uint32_t first,
                                    uint32_t count, ContactSums& S) {
  const Transpose tr = load_transpose();
  const double nscale = kBlocks ? 1.0 / 32767 : 1.0;
  constexpr bool kCodes = kLayout == kBricksI16;
  Consts c;
  make_consts(F, nscale, kCodes, c);
  Acc acc;
  start(acc);
  acc.dunit = kCodes ? F.map->bricks_scale : 1.0;
  acc.unit = acc.dunit * nscale;
  alignas(64) float bu[3][kSpan], bq[3][kSpan], bv[kSpan];
  // Spans from the range's start (a block's), taken first to last or last to first (F.reverse); each span's
  // float sums go to the double ones at its end, so that both orders add the same partial sums.
  const uint32_t end = first + count, b0 = kBlocks ? first & ~15u : first;
  const uint32_t spans = (end - b0 + kSpan - 1) / kSpan;
  for (uint32_t sp = 0; sp < spans; ++sp) {
    const uint32_t b = b0 + (F.reverse ? spans - 1 - sp : sp) * kSpan;
    const uint32_t bend = end - b > kSpan ? b + kSpan : end;
    for (uint32_t i = b, s = 0; i < bend; i += 16, s += 16) {
      __mmask16 valid = bend - i >= 16 ? __mmask16(0xFFFF) : first_bits(bend - i);
      __m512 q[3], u[3];
      if (kBlocks) {
        if (i < first) valid &= __mmask16(~first_bits(first - i));
        const vs_pointshell_block& bk = shell.blocks[i >> 4];
        const __m512 scale = _mm512_set1_ps(bk.scale);
        for (int a = 0; a < 3; ++a)
          q[a] = _mm512_fmadd_ps(load_i16(bk.q16[a]), scale, _mm512_set1_ps(bk.origin[a]));
      } else {
        __m512 p[3];
        load16(shell.points + 3 * uint64_t(i), bend - i >= 16 ? 16 : bend - i, tr, p[0], p[1], p[2]);
        for (int a = 0; a < 3; ++a) q[a] = _mm512_sub_ps(p[a], c.cl[a]);
      }
      for (int a = 0; a < 3; ++a) _mm512_store_ps(bq[a] + s, q[a]);
      _mm512_store_ps(bv + s, lookup16<kTrilinear, kLayout>(c, q, valid, u));
      if (!kTrilinear)
        for (int a = 0; a < 3; ++a) _mm512_store_ps(bu[a] + s, u[a]);
    }
    for (uint32_t i = b, s = 0; i < bend; i += 16, s += 16) {
      const __m512 v = _mm512_load_ps(bv + s);
      const __mmask16 ok = _mm512_cmp_ps_mask(v, c.far, _CMP_GT_OQ);
      __m512 q[3], nv[3];
      if (kBlocks) {
        const vs_pointshell_block& bk = shell.blocks[i >> 4];
        for (int a = 0; a < 3; ++a) nv[a] = load_i16(bk.n16[a]);
      } else {
        load16(shell.normals + 3 * uint64_t(i), bend - i >= 16 ? 16 : bend - i, tr, nv[0], nv[1], nv[2]);
      }
      for (int a = 0; a < 3; ++a) q[a] = _mm512_load_ps(bq[a] + s);
      __m512 d = v;
      if (!kTrilinear) {
        __m512 u[3];
        for (int a = 0; a < 3; ++a) u[a] = _mm512_load_ps(bu[a] + s);
        d = plane16(c, v, u, nv);
      }
      add16(acc, d, ok, q, nv);
    }
    flush(acc, S);
  }
  finish(acc, S);
}

template <Layout kLayout, bool kBlocks>
VOXSHELL_TARGET_AVX512 void range_mode(const ContactFrame& F, const vs_pointshell& shell, uint32_t first,
                                       uint32_t count, ContactSums& S) {
  F.trilinear ? range_t<true, kLayout, kBlocks>(F, shell, first, count, S)
              : range_t<false, kLayout, kBlocks>(F, shell, first, count, S);
}

template <bool kBlocks>
VOXSHELL_TARGET_AVX512 void range_layout(const ContactFrame& F, const vs_pointshell& shell, uint32_t first,
                                         uint32_t count, ContactSums& S) {
  // Int16 bricks are read in their codes: not for a scale that float cannot carry (a hostile file).
  const vs_voxmap& m = *F.map;
  const bool codes_fit = m.bricks_scale >= 1e-30 && m.voxel_size / m.bricks_scale <= 1e30;
  if (!m.bricks || (m.bricks_encoding == VS_ENCODING_I16 && !codes_fit))
    range_mode<kPlain, kBlocks>(F, shell, first, count, S);
  else if (m.bricks_encoding == VS_ENCODING_I16)
    range_mode<kBricksI16, kBlocks>(F, shell, first, count, S);
  else
    range_mode<kBricksF32, kBlocks>(F, shell, first, count, S);
}

// The layouts attached to the shell and the voxmap pick the instance.
VOXSHELL_TARGET_AVX512 void range_avx512(const ContactFrame& F, const vs_pointshell& shell, uint32_t first,
                                         uint32_t count, ContactSums& S) {
  if (shell.blocks && uint64_t(shell.block_count) * 16 >= shell.point_count)
    range_layout<true>(F, shell, first, count, S);
  else
    range_layout<false>(F, shell, first, count, S);
}

}  // namespace

ContactRangeFn contact_range_avx512() {
  return simd::avx512() ? &range_avx512 : nullptr;
}
#else
ContactRangeFn contact_range_avx512() {
  return nullptr;
}
#endif

}  // namespace voxshell::detail
