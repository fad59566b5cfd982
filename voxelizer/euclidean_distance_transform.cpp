#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "runtime/src/simd_dispatch.h"

// The x pass's seed lookups by AVX-512 gathers where the CPU has them.
#if VOXSHELL_OFFLINE_SIMD
#include <immintrin.h>
#endif

namespace voxshell {
namespace {

constexpr int64_t kInfD = kEdtInf;
constexpr uint32_t kOutside = 0xFFFFFFFEu;  // a gathered word outside the region

struct LineBuffers {
  // Squared distances are integers; the envelope's breakpoints are fractions num / den (den > 0) compared by
  // cross-multiplication (in 128 bits when the grid is large enough for 64 to overflow), so the transform is
  // exact with no division.
  std::vector<int64_t> f, d, g, z_num, z_den;  // g[q] = f[q] + q^2
  std::vector<int> v, src;
  std::vector<uint32_t> nearest;
  void resize(size_t n) {
    if (f.size() >= n) return;
    f.resize(n);
    d.resize(n);
    g.resize(n);
    v.resize(n);
    src.resize(n);
    nearest.resize(n);
    z_num.resize(n + 1);
    z_den.resize(n + 1);
  }
};

// a / b <= c / d for b, d > 0.
template <bool kWide>
inline bool frac_le(int64_t a, int64_t b, int64_t c, int64_t d) {
  if constexpr (kWide)
    return __int128(a) * d <= __int128(c) * b;
  else
    return a * d <= c * b;
}

// 1D: d[q] = min_p (q-p)^2 + f[p] (f = kInfD: no seed) and src[q] the minimizing p (the lowest among equals);
// false, with neither written, when every f is kInfD.
template <bool kWide>
bool envelope(int n, LineBuffers& b) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (b.f[q] == kInfD) continue;
    b.g[q] = b.f[q] + int64_t(q) * q;
    while (k >= 0) {
      // Intersection of the parabolas from v[k] and q: s = (g[q] - g[p]) / (2 (q - p)).
      const int p = b.v[k];
      const int64_t num = b.g[q] - b.g[p], den = 2 * int64_t(q - p);
      if (k > 0 && frac_le<kWide>(num, den, b.z_num[k], b.z_den[k])) {
        --k;
      } else {
        ++k;
        b.v[k] = q;
        b.z_num[k] = num;
        b.z_den[k] = den;
        break;
      }
    }
    if (k < 0) {
      k = 0;
      b.v[0] = q;  // z[0] is -infinity
    }
  }
  if (k < 0) return false;
  // z[k + 1] is +infinity.
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && !frac_le<kWide>(q, 1, b.z_num[j + 1], b.z_den[j + 1])) ++j;  // z[j + 1] < q
    const int p = b.v[j];
    b.d[q] = int64_t(q - p) * (q - p) + b.f[p];
    b.src[q] = p;
  }
  return true;
}

struct SeedYz {
  int32_t y, z;
};

// The y and x passes by the window: d = min over |e| <= kWindow of e^2 + f[q + e] for each voxel q of a line,
// sixteen voxels at a time, each group stopping once e^2 passes every lane's limit (its best so far, or its
// cap if smaller); the lowest q + e among equals. This is exact for a voxel whose limit the window reaches,
// and costs the voxel's depth rather than the line's length, so that shallow voxels (most of a solid's) skip
// the envelope. The envelope remains for lines where the window is not enough, which keeps the transform
// linear.
constexpr int kWindow = 128;         // a few times a solid's depth at N = 256
constexpr int kSteps = 4;            // window steps between tests of the lanes' limits (kWindow a multiple)
constexpr int32_t kInf32 = 1 << 30;  // a window's answer for a voxel without a seed in reach
constexpr int kLanes = 16;
// The window's words: a value and its voxel in one int32, (value << kOffsetBits) + (offset + kWindow), so
// that a step is one minimum (values first, then the lower voxel: the lower offset) and no selects. The
// offsets reach
// +-kWindow; values stay below kMaxValue, and kNoValue (no voxel) plus any step's d^2 is still an int32.
constexpr int kOffsetBits = 9;
static_assert(2 * kWindow < (1 << kOffsetBits));
constexpr int32_t kNoValue = 0x7F000000;
constexpr int32_t kMaxValue = kNoValue >> kOffsetBits;
static_assert(int64_t(kNoValue) + (int64_t(kWindow) * kWindow << kOffsetBits) + kWindow < INT32_MAX);
constexpr int32_t packed(int32_t value) {
  return (value << kOffsetBits) + kWindow;
}
typedef int32_t LaneInts __attribute__((vector_size(4 * kLanes)));

// The largest lane, by halving (a loop over the lanes compiles to one extraction per lane).
__attribute__((always_inline)) inline int32_t lane_max(LaneInts v) {
  static_assert(kLanes == 16);
  LaneInts t = __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
  v = v > t ? v : t;
  t = __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
  v = v > t ? v : t;
  t = __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
  v = v > t ? v : t;
  t = __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
  v = v > t ? v : t;
  return v[0];
}

// One group: f points at the lanes' own values, each lane's line running kStride words a step (1: the lanes
// are neighbours along one line; kLanes: neighbouring lines, a row of kLanes words a step), readable kWindow
// steps either way (packed() words, kNoValue where there is no voxel). best (kInf32: none) and off (the
// minimizing e) out; false if some lane's limit lies beyond the window.
template <int kStride>
__attribute__((always_inline)) inline bool window_group(const int32_t* f, const LaneInts& cap, LaneInts& best,
                                                        LaneInts& off) {
  LaneInts b;
  std::memcpy(&b, f, sizeof b);
  auto step = [&](int d) {
    LaneInts lo, hi;
    std::memcpy(&lo, f - d * kStride, sizeof lo);
    std::memcpy(&hi, f + d * kStride, sizeof hi);
    lo += (d * d << kOffsetBits) - d, hi += (d * d << kOffsetBits) + d;
    b = lo < b ? lo : b;
    b = hi < b ? hi : b;
  };
  // The limits are tested every kSteps steps (the test, a reduction across the lanes, costs more than a step;
  // a step past every limit finds nothing better, and no tie either).
  for (int d = 1;; d += kSteps) {
    const LaneInts v = b >> kOffsetBits, lim = v < cap ? v : cap;
    if (d * d > lane_max(lim)) break;
    if (d > kWindow) return false;
    for (int s = 0; s < kSteps; ++s) step(d + s);
  }
  const LaneInts v = b >> kOffsetBits, none = b >= kNoValue;
  best = none ? kInf32 : v;
  off = none ? 0 : (b & ((1 << kOffsetBits) - 1)) - kWindow;  // 0: the lane's own voxel
  return true;
}

// Along a line: f holds n packed() values with kWindow + kLanes words of kNoValue on both sides; cap: each
// voxel's cap (< kMaxValue). best and src (the minimizing voxel) out; false if the window is not enough for
// some voxel.
VOXSHELL_WIDE_CLONES
bool window_row(const int32_t* f, int n, const int32_t* cap, int32_t* best, int32_t* src) {
  LaneInts lane;
  for (int l = 0; l < kLanes; ++l) lane[l] = l;
  for (int q0 = 0; q0 < n; q0 += kLanes) {
    if (q0 + kLanes > n && n >= kLanes) q0 = n - kLanes;  // the last group overlaps the one before
    LaneInts c, b, e;
    std::memcpy(&c, cap + q0, sizeof c);
    if (n < kLanes)
      for (int l = n; l < kLanes; ++l) c[l] = 0;  // lanes past the row: nothing to find
    if (!window_group<1>(f + q0, c, b, e)) return false;
    e += lane + q0;
    const size_t lanes = size_t(std::min(kLanes, n - q0));
    std::memcpy(best + q0, &b, sizeof(int32_t) * lanes);
    std::memcpy(src + q0, &e, sizeof(int32_t) * lanes);
    if (q0 + kLanes >= n) break;
  }
  return true;
}

// The y pass works on blocks of kLanes neighbouring y-lines (i, *, k) of one z-plane, copied row by row (a
// row segment, one cache line, at a time) into a buffer of rows kLanes words wide: each lane is a line, and a
// window step reads one row of the buffer. in: the block's n rows (kOutside outside the region); f: the
// lanes' squared distances along z (packed()), kWindow rows of kNoValue either side of rows [0, n); out: each
// voxel's nearest seed so far (in's words where they are kOutside). seed_z: the seeds' z; k the plane's.
// false if the window is not enough for some voxel (out then incomplete).
VOXSHELL_WIDE_CLONES
bool window_block(const uint32_t* __restrict in, int32_t* __restrict f, const int32_t* __restrict seed_z,
                  int32_t k, int32_t window_cap, int n, uint32_t* __restrict out) {
  // A load without a condition (seed 0 stands in for a word without a seed): no branch in the loop.
  const size_t words = size_t(n) * kLanes;
  for (size_t q = 0; q < words; ++q) {
    const uint32_t s = in[q];
    const bool none = s >= kOutside;
    const int32_t dz = seed_z[none ? 0 : s] - k;
    f[q] = none ? kNoValue : packed(dz * dz);  // within the cap (the z pass)
  }
  LaneInts lane;
  for (int l = 0; l < kLanes; ++l) lane[l] = l;
  for (int q = 0; q < n; ++q) {
    const uint32_t* row = in + size_t(q) * kLanes;
    LaneInts words_q, b, e;
    std::memcpy(&words_q, row, sizeof words_q);
    const LaneInts c = (words_q != int32_t(kOutside)) & window_cap;
    if (!window_group<kLanes>(f + size_t(q) * kLanes, c, b, e)) return false;
    int32_t src[kLanes], best[kLanes];
    e = (e + q) * kLanes + lane;  // the source's word in `in`
    std::memcpy(src, &e, sizeof src);
    std::memcpy(best, &b, sizeof best);
    uint32_t* o = out + size_t(q) * kLanes;
    for (int l = 0; l < kLanes; ++l) {
      const uint32_t from = in[src[l]];
      o[l] = row[l] == kOutside ? kOutside : best[l] < kInf32 ? from : kNoSeed;
    }
  }
  return true;
}

struct BlockBuffers {
  std::vector<uint32_t> in, out;
  std::vector<int32_t> f;
  int dirty = 0;  // f's rows from 0 on that may hold words other than kNoValue
  void resize(size_t rows) {
    if (in.size() >= rows * kLanes) return;
    in.resize(rows * kLanes);
    out.resize(rows * kLanes);
    f.assign((rows + 2 * size_t(kWindow)) * kLanes, kNoValue);
  }
  int32_t* f0() { return f.data() + size_t(kWindow) * kLanes; }
};

RowSpan span_of(const std::vector<RowSpan>* region, size_t row, uint32_t nx) {
  return region ? (*region)[row] : RowSpan{0, int(nx)};
}

struct RowBuffers {
  std::vector<int32_t> f, cap, best, src;
  std::vector<int64_t> partial, caps64;
  void resize(size_t n) {
    const size_t padded = n + 2 * (kWindow + kLanes);
    if (f.size() >= padded) return;
    f.assign(padded, kNoValue);
    cap.resize(n + kLanes);
    best.resize(n + kLanes);
    src.resize(n + kLanes);
    partial.resize(n);
    caps64.resize(n);
  }
};

// The z pass's scans over one row's voxels [lo, hi), id and z the last seed met in each column (kNoSeed and a
// sentinel if none). Up: each word takes it, and below its z. Down: each word takes the nearer of that and
// the seed met on the way down (ties below), or kNoSeed beyond `reach`. The pointers are the compiler's to
// assume apart: the words may alias anything, which would otherwise reload every pointer at every store (and
// keep the loops scalar).
constexpr int32_t kZBelow = -(1 << 30), kZAbove = (1 << 30) + (1 << 21), kZFar = 1 << 29;
VOXSHELL_WIDE_CLONES
void z_scan_up(AliasU32* __restrict w, int32_t* __restrict below, const uint32_t* __restrict id,
               const int32_t* __restrict z, int lo, int hi) {
  for (int i = lo; i < hi; ++i) w[i] = id[i], below[i] = z[i];
}
VOXSHELL_WIDE_CLONES
void z_scan_down(AliasU32* __restrict w, const int32_t* __restrict below, const uint32_t* __restrict id,
                 const int32_t* __restrict z, int32_t k, int32_t reach, int lo, int hi) {
  for (int i = lo; i < hi; ++i) {
    const int32_t db = k - below[i], da = z[i] - k;
    w[i] = std::min(db, da) > reach ? kNoSeed : (db <= da ? w[i] : id[i]);
  }
}

// The x pass's inputs for a row of n voxels: each voxel's squared distance to its seed so far (kInfD without
// one; the y and z parts) in partial, and its cap (the caller's in caps) lowered to that and to cap2. Returns
// the largest cap; any: whether some voxel has a seed. Without a branch (seed 0 stands in for none), so that
// the seeds' lookups overlap.
VOXSHELL_WIDE_CLONES
int64_t x_row_caps(const AliasU32* __restrict w, const SeedYz* __restrict yz, int64_t j, int64_t k,
                   int64_t cap2, uint32_t n, int64_t* __restrict partial, int64_t* __restrict caps,
                   bool* any) {
  int64_t line_cap = -1;
  bool seeded = false;
  for (uint32_t q = 0; q < n; ++q) {
    const uint32_t s = w[q];
    const bool none = s == kNoSeed;
    const SeedYz c = yz[none ? 0 : s];
    const int64_t dy = c.y - j, dz = c.z - k;
    const int64_t p = none ? kInfD : dy * dy + dz * dz;
    const int64_t cap = std::min({caps[q], p, cap2});
    partial[q] = p;
    caps[q] = cap;
    line_cap = std::max(line_cap, cap);
    seeded |= !none;
  }
  *any = seeded;
  return line_cap;
}

#if VOXSHELL_OFFLINE_SIMD
// GCC 12 takes the undefined source vector inside its own AVX-512 intrinsics for an uninitialised use.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
// x_row_caps() eight voxels at a time, the seeds' (y, z) gathered as 64-bit words.
VOXSHELL_TARGET_AVX512 int64_t x_row_caps_avx512(const AliasU32* w, const SeedYz* yz, int64_t j, int64_t k,
                                                 int64_t cap2, uint32_t n, int64_t* partial, int64_t* caps,
                                                 bool* any) {
  static_assert(sizeof(SeedYz) == 8 && offsetof(SeedYz, z) == 4, "a seed's y and z in one 64-bit word");
  const __m512i vj = _mm512_set1_epi64(j), vk = _mm512_set1_epi64(k), vcap2 = _mm512_set1_epi64(cap2),
                inf = _mm512_set1_epi64(kInfD);
  const __m256i no_seed = _mm256_set1_epi32(int32_t(kNoSeed));
  __m512i line_cap = _mm512_set1_epi64(-1);
  __mmask8 seeded = 0;
  for (uint32_t q = 0; q < n; q += 8) {
    const __mmask8 live = __mmask8(n - q >= 8 ? 0xFF : (1u << (n - q)) - 1);
    const __m256i s = _mm256_mask_loadu_epi32(no_seed, live, w + q);
    const __mmask8 some = _mm256_cmpneq_epi32_mask(s, no_seed);
    const __m512i c = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), some, s, yz, 8);
    const __m512i dy = _mm512_sub_epi64(_mm512_srai_epi64(_mm512_slli_epi64(c, 32), 32), vj);
    const __m512i dz = _mm512_sub_epi64(_mm512_srai_epi64(c, 32), vk);
    const __m512i p = _mm512_mask_blend_epi64(
        some, inf, _mm512_add_epi64(_mm512_mullo_epi64(dy, dy), _mm512_mullo_epi64(dz, dz)));
    const __m512i given = _mm512_maskz_loadu_epi64(live, caps + q);
    const __m512i cap = _mm512_min_epi64(_mm512_min_epi64(given, p), vcap2);
    _mm512_mask_storeu_epi64(partial + q, live, p);
    _mm512_mask_storeu_epi64(caps + q, live, cap);
    line_cap = _mm512_mask_max_epi64(line_cap, live, line_cap, cap);
    seeded |= some;
  }
  *any = seeded != 0;
  return _mm512_reduce_max_epi64(line_cap);
}
#pragma GCC diagnostic pop

#endif

// The window's inputs from x_row_caps()'s (narrow: every cap fits an int32).
VOXSHELL_WIDE_CLONES
void x_row_window_input(const int64_t* __restrict partial, const int64_t* __restrict caps, int64_t line_cap,
                        uint32_t n, int32_t* __restrict f, int32_t* __restrict cap32) {
  for (uint32_t q = 0; q < n; ++q) {
    f[q] = partial[q] > line_cap ? kNoValue : packed(int32_t(partial[q]));
    cap32[q] = int32_t(caps[q]);
  }
}

// The seeds' coordinates the passes look up: z alone for the y pass (half the cache lines), y and z for the
// last. (One entry at least: a voxel without a seed reads seed 0's, and discards it.)
void seed_coordinates(const GridSpec& g, const std::vector<uint64_t>& seeds, std::vector<SeedYz>& yz,
                      std::vector<int32_t>& seed_z) {
  const size_t plane = size_t(g.nx) * g.ny;
  yz.resize(std::max<size_t>(1, seeds.size()));
  seed_z.resize(yz.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, seeds.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t s = r.begin(); s != r.end(); ++s) {
                        yz[s] = {int32_t(seeds[s] / g.nx % g.ny), int32_t(seeds[s] / plane)};
                        seed_z[s] = yz[s].z;
                      }
                    });
}

// z: each voxel's nearest seed along its z-line (ties below), by a scan up and a scan down the slab of rows
// with the same y, whole rows at a time. The scan up leaves the last seed at or below in the words and its z
// in `below` (a sentinel far below if none); the scan down compares it with the next seed at or above.
void z_pass(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
            int64_t cap2, AliasU32* ids, const std::vector<RowSpan>* region) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  const size_t plane = size_t(nx) * ny;
  // The largest distance along z within the cap:
  int64_t reach = int64_t(std::sqrt(double(std::min(cap2, int64_t(kZFar) * kZFar))));
  while (reach * reach > cap2) --reach;
  while (reach < kZFar && (reach + 1) * (reach + 1) <= cap2) ++reach;
  struct Slab {
    std::vector<uint32_t> id;
    std::vector<int32_t> z, below;
  };
  tbb::enumerable_thread_specific<Slab> slabs;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, ny, 1), [&](const tbb::blocked_range<uint32_t>& r) {
    Slab& sl = slabs.local();
    sl.id.resize(nx), sl.z.resize(nx), sl.below.resize(plane / ny * nz);
    for (uint32_t j = r.begin(); j != r.end(); ++j) {
      std::fill(sl.id.begin(), sl.id.end(), kNoSeed);
      std::fill(sl.z.begin(), sl.z.end(), kZBelow);
      for (uint32_t k = 0; k < nz; ++k) {
        const size_t row = j + size_t(k) * ny;
        for (size_t s = row_start[row]; s < row_start[row + 1]; ++s) {
          const size_t x = seeds[s] - row * nx;
          sl.id[x] = uint32_t(s), sl.z[x] = int32_t(k);
        }
        const RowSpan sp = span_of(region, row, nx);
        z_scan_up(ids + row * nx, sl.below.data() + size_t(k) * nx, sl.id.data(), sl.z.data(), sp.lo, sp.hi);
      }
      std::fill(sl.id.begin(), sl.id.end(), kNoSeed);
      std::fill(sl.z.begin(), sl.z.end(), kZAbove);
      for (uint32_t k = nz; k-- > 0;) {
        const size_t row = j + size_t(k) * ny;
        for (size_t s = row_start[row]; s < row_start[row + 1]; ++s) {
          const size_t x = seeds[s] - row * nx;
          sl.id[x] = uint32_t(s), sl.z[x] = int32_t(k);
        }
        const RowSpan sp = span_of(region, row, nx);
        z_scan_down(ids + row * nx, sl.below.data() + size_t(k) * nx, sl.id.data(), sl.z.data(), int32_t(k),
                    int32_t(reach), sp.lo, sp.hi);
      }
    }
  });
}

// y: lines (i, *, k), kLanes neighbours in x at a time, by the window if it is enough, else each line by the
// envelope.
template <bool kWide>
void y_pass(const GridSpec& g, const std::vector<int32_t>& seed_z, int64_t cap2, AliasU32* ids,
            const std::vector<RowSpan>* region, tbb::enumerable_thread_specific<LineBuffers>& buffers) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  const bool narrow = cap2 < kMaxValue - int64_t(kWindow) * kWindow;  // else every line takes the envelope
  const int32_t window_cap = narrow ? int32_t(cap2) : 0;
  tbb::enumerable_thread_specific<BlockBuffers> block_buffers;
  const uint32_t chunks = (nx + kLanes - 1) / kLanes;
  // A plane's blocks one after another on one thread, so that each block's row segments follow the previous
  // block's in memory.
  const tbb::blocked_range<size_t> y_tasks(0, size_t(chunks) * nz, chunks);
  tbb::parallel_for(y_tasks, [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    BlockBuffers& bb = block_buffers.local();
    b.resize(ny);
    bb.resize(ny);
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t k = uint32_t(task / chunks);
      const uint32_t i0 = uint32_t(task % chunks) * kLanes, i1 = std::min(nx, i0 + kLanes);
      const size_t row0 = size_t(k) * ny;
      // Row j's region voxels among the block's columns: [a, c), empty when a >= c.
      auto cut = [&](uint32_t j) {
        const RowSpan sp = span_of(region, row0 + j, nx);
        return std::pair<uint32_t, uint32_t>(uint32_t(std::max(sp.lo, int(i0))),
                                             uint32_t(std::min(sp.hi, int(i1))));
      };
      uint32_t q0 = ny, q1 = 0;
      for (uint32_t j = 0; j < ny; ++j) {
        const auto [a, c] = cut(j);
        if (a < c) q0 = std::min(q0, j), q1 = j + 1;
      }
      if (q0 >= q1) continue;
      const int n = int(q1 - q0);
      bool any = false;
      for (uint32_t j = q0; j < q1; ++j) {
        const auto [a, c] = cut(j);
        uint32_t* row = bb.in.data() + size_t(j - q0) * kLanes;
        std::fill(row, row + kLanes, kOutside);
        const AliasU32* src = ids + (row0 + j) * nx;
        for (uint32_t i = a; i < c; ++i) {
          row[i - i0] = src[i];
          any |= src[i] != kNoSeed;
        }
      }
      if (!any) continue;  // no seed within the cap in the block: its words stay kNoSeed
      int32_t* f = bb.f0();
      if (bb.dirty > n) std::fill(f + size_t(n) * kLanes, f + size_t(bb.dirty) * kLanes, kNoValue);
      bb.dirty = n;
      const uint32_t* in = bb.in.data();
      uint32_t* out = bb.out.data();
      if (!narrow || !window_block(in, f, seed_z.data(), int32_t(k), window_cap, n, out)) {
        for (uint32_t l = 0; l < i1 - i0; ++l) {
          bool seeded = false;
          for (int q = 0; q < n; ++q) {
            const uint32_t s = in[size_t(q) * kLanes + l];
            const int64_t dz = s >= kOutside ? 0 : seed_z[s] - int32_t(k);
            b.f[q] = s >= kOutside ? kInfD : dz * dz;
            seeded |= s < kOutside;
          }
          if (seeded) envelope<kWide>(n, b);
          for (int q = 0; q < n; ++q) {
            const uint32_t s = in[size_t(q) * kLanes + l];
            out[size_t(q) * kLanes + l] = s == kOutside || !seeded ? s : in[size_t(b.src[q]) * kLanes + l];
          }
        }
      }
      for (uint32_t j = q0; j < q1; ++j) {
        const auto [a, c] = cut(j);
        const uint32_t* row = out + size_t(j - q0) * kLanes;
        AliasU32* dst = ids + (row0 + j) * nx;
        for (uint32_t i = a; i < c; ++i) dst[i] = row[i - i0];
      }
    }
  });
}

// x: each row in place, under the caller's caps (by the window, else by the envelope), then to the caller.
template <bool kWide>
void x_pass(const GridSpec& g, const std::vector<SeedYz>& yz, size_t seed_count, int64_t cap2, AliasU32* ids,
            const EdtLastPass& last, const std::vector<RowSpan>* region,
            tbb::enumerable_thread_specific<LineBuffers>& buffers) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  const bool narrow = cap2 < kMaxValue - int64_t(kWindow) * kWindow;  // else every line takes the envelope
#if VOXSHELL_OFFLINE_SIMD
  // (The gather's indices are signed 32-bit.)
  const bool gather = simd::avx512() && seed_count < (size_t(1) << 31);
#else
  (void)seed_count;
#endif
  tbb::enumerable_thread_specific<RowBuffers> row_buffers;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, size_t(ny) * nz, 16), [&](const tbb::blocked_range<size_t>& r) {
        LineBuffers& b = buffers.local();
        RowBuffers& rb = row_buffers.local();
        b.resize(nx);
        rb.resize(nx);
        for (size_t row = r.begin(); row != r.end(); ++row) {
          const RowSpan sp = span_of(region, row, nx);
          if (sp.lo >= sp.hi) continue;
          const EdtRow view{uint32_t(row % ny), uint32_t(row / ny), uint32_t(sp.lo), uint32_t(sp.hi)};
          const AliasU32* w = ids + row * nx + sp.lo;
          const uint32_t n = view.hi - view.lo;
          uint32_t* nearest = b.nearest.data();
          int64_t* dist2 = b.d.data();
          auto finish_none = [&] {
            std::fill(nearest, nearest + n, kNoSeed);
            std::fill(dist2, dist2 + n, kInfD);
            last.finish(view, nearest, dist2);
          };
          last.caps(view, rb.caps64.data());
          bool any = false;
      // Sources beyond every voxel's cap serve none.
#if VOXSHELL_OFFLINE_SIMD
          const int64_t line_cap = gather ? x_row_caps_avx512(w, yz.data(), view.j, view.k, cap2, n,
                                                              rb.partial.data(), rb.caps64.data(), &any)
                                          : x_row_caps(w, yz.data(), view.j, view.k, cap2, n,
                                                       rb.partial.data(), rb.caps64.data(), &any);
#else
      const int64_t line_cap =
          x_row_caps(w, yz.data(), view.j, view.k, cap2, n, rb.partial.data(), rb.caps64.data(), &any);
#endif
          if (!any) {
            finish_none();
            continue;
          }
          bool done = false;
          if (narrow) {
            int32_t* f = rb.f.data() + kWindow + kLanes;
            x_row_window_input(rb.partial.data(), rb.caps64.data(), line_cap, n, f, rb.cap.data());
            std::fill(f + n, f + n + kWindow + kLanes, kNoValue);
            done = window_row(f, int(n), rb.cap.data(), rb.best.data(), rb.src.data());
            if (done)
              for (uint32_t q = 0; q < n; ++q) {
                const bool found = rb.best[q] < kInf32;
                nearest[q] = found ? w[rb.src[q]] : kNoSeed;
                dist2[q] = found ? rb.best[q] : kInfD;
              }
          }
          if (!done) {
            for (uint32_t q = 0; q < n; ++q) b.f[q] = rb.partial[q] > line_cap ? kInfD : rb.partial[q];
            if (!envelope<kWide>(int(n), b)) {
              finish_none();
              continue;
            }
            for (uint32_t q = 0; q < n; ++q) nearest[q] = w[b.src[q]];
          }
          last.finish(view, nearest, dist2);
        }
      });
}

template <bool kWide>
void transform(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
               int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
  std::vector<SeedYz> yz;
  std::vector<int32_t> seed_z;
  seed_coordinates(g, seeds, yz, seed_z);
  z_pass(g, seeds, row_start, cap2, ids, region);
  tbb::enumerable_thread_specific<LineBuffers> buffers;
  y_pass<kWide>(g, seed_z, cap2, ids, region, buffers);
  if (last.ready) last.ready();
  x_pass<kWide>(g, yz, seeds.size(), cap2, ids, last, region, buffers);
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, const std::vector<uint64_t>& seeds,
                      const std::vector<size_t>& row_start, int64_t cap2, AliasU32* ids,
                      const EdtLastPass& last, const std::vector<RowSpan>* region) {
  // Squared distances reach 3 D^2 and the envelope's cross products 8 D^3 (D the longest side): 64 bits hold
  // them up to D = 2^19.
  assert(seeds.size() < kOutside && "seed ids must leave room for kOutside and kNoSeed");
  const uint32_t longest = std::max({g.nx, g.ny, g.nz});
  if (longest <= (1u << 19))
    transform<false>(g, seeds, row_start, cap2, ids, last, region);
  else
    transform<true>(g, seeds, row_start, cap2, ids, last, region);
}

}  // namespace voxshell
