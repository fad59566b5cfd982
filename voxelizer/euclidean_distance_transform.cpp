#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <limits>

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

// r / d for 32-bit r by one multiplication (D. Lemire, O. Kaser & N. Kurz, "Faster Remainder by Direct
// Computation", Software: Practice and Experience 49, 2019): the row of a packed seed to its z.
struct DivideBy {
  uint64_t c;
  bool one;
  explicit DivideBy(uint32_t d) : c(d > 1 ? UINT64_MAX / d + 1 : 0), one(d == 1) {}
  uint32_t operator()(uint32_t r) const { return one ? r : uint32_t((__uint128_t(c) * r) >> 64); }
};

// A block of kColumns neighbouring y-lines (i, *, k) of one z-plane, gathered into line-major arrays so that the
// plane is read and written a row segment (one cache line) at a time.
constexpr uint32_t kColumns = 16;
struct Block {
  uint32_t i0, i1, q0, q1;              // lines i in [i0, i1), voxels j in [q0, q1) along them
  uint32_t lo[kColumns], hi[kColumns];  // each line's voxels in the region (a hull)
  size_t at(uint32_t i, uint32_t q) const { return size_t(i - i0) * (q1 - q0) + (q - q0); }
};

RowSpan span_of(const std::vector<RowSpan>* region, size_t row, uint32_t nx) {
  return region ? (*region)[row] : RowSpan{0, int(nx)};
}

template <bool kWide>
void transform(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
               int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;

  // z: each voxel's nearest seed along its z-line (ties below), by a scan up and a scan down the slab of rows
  // with the same y, whole rows at a time. The scan up leaves the last seed at or below in the words (a
  // sentinel far below if none), the scan down compares it with the next seed at or above.
  constexpr int32_t kBelow = -(1 << 30), kAbove = (1 << 30) + (1 << 21), kFar = 1 << 29;
  tbb::enumerable_thread_specific<std::vector<int32_t>> slab_buffers;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, ny, 1), [&](const tbb::blocked_range<uint32_t>& r) {
    std::vector<int32_t>& seen = slab_buffers.local();
    seen.resize(nx);
    for (uint32_t j = r.begin(); j != r.end(); ++j) {
      std::fill(seen.begin(), seen.end(), kBelow);
      for (uint32_t k = 0; k < nz; ++k) {
        const size_t row = j + size_t(k) * ny;
        for (size_t s = row_start[row]; s < row_start[row + 1]; ++s) seen[seeds[s] - row * nx] = int32_t(k);
        const RowSpan sp = span_of(region, row, nx);
        AliasU32* w = ids + row * nx;
        for (int i = sp.lo; i < sp.hi; ++i) w[i] = uint32_t(seen[size_t(i)]);
      }
      std::fill(seen.begin(), seen.end(), kAbove);
      for (uint32_t k = nz; k-- > 0;) {
        const size_t row = j + size_t(k) * ny;
        for (size_t s = row_start[row]; s < row_start[row + 1]; ++s) seen[seeds[s] - row * nx] = int32_t(k);
        const RowSpan sp = span_of(region, row, nx);
        AliasU32* w = ids + row * nx;
        const int32_t kk = int32_t(k);
        for (int i = sp.lo; i < sp.hi; ++i) {
          const int32_t below = int32_t(w[i]), above = seen[size_t(i)];
          const int32_t db = kk - below, da = above - kk;
          const int32_t d = std::min(db, da);
          const bool none = d >= kFar || int64_t(d) * d > cap2;
          w[i] = none ? kNoSeed : uint32_t(db <= da ? below : above);
        }
      }
    }
  });

  tbb::enumerable_thread_specific<LineBuffers> buffers;
  tbb::enumerable_thread_specific<std::vector<uint32_t>> block_buffers;
  // y: lines (i, *, k), a block of neighbours in x at a time. A word in: its seed's z; out: its seed's row.
  const uint32_t chunks = (nx + kColumns - 1) / kColumns;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(chunks) * nz, 4), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    std::vector<uint32_t>& words = block_buffers.local();
    b.resize(ny);
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t k = uint32_t(task / chunks);
      Block bl;
      bl.i0 = uint32_t(task % chunks) * kColumns, bl.i1 = std::min(nx, bl.i0 + kColumns);
      const uint32_t w = bl.i1 - bl.i0;
      const size_t row0 = size_t(k) * ny;
      std::fill(bl.lo, bl.lo + w, ny), std::fill(bl.hi, bl.hi + w, 0u);
      bl.q0 = ny, bl.q1 = 0;
      for (uint32_t j = 0; j < ny; ++j) {
        const RowSpan sp = span_of(region, row0 + j, nx);
        const uint32_t a = uint32_t(std::max(sp.lo, int(bl.i0))), c = uint32_t(std::min(sp.hi, int(bl.i1)));
        if (a >= c) continue;
        bl.q0 = std::min(bl.q0, j), bl.q1 = j + 1;
        for (uint32_t i = a; i < c; ++i) {
          bl.lo[i - bl.i0] = std::min(bl.lo[i - bl.i0], j);
          bl.hi[i - bl.i0] = j + 1;
        }
      }
      if (bl.q0 >= bl.q1) continue;
      const size_t cells = size_t(w) * (bl.q1 - bl.q0);
      if (words.size() < cells) words.resize(cells);
      std::fill(words.begin(), words.begin() + ptrdiff_t(cells), kOutside);
      for (uint32_t j = bl.q0; j < bl.q1; ++j) {
        const RowSpan sp = span_of(region, row0 + j, nx);
        const uint32_t a = uint32_t(std::max(sp.lo, int(bl.i0))), c = uint32_t(std::min(sp.hi, int(bl.i1)));
        const AliasU32* src = ids + (row0 + j) * nx;
        for (uint32_t i = a; i < c; ++i) words[bl.at(i, j)] = src[i];
      }
      bool changed = false;
      for (uint32_t i = bl.i0; i < bl.i1; ++i) {
        const uint32_t j0 = bl.lo[i - bl.i0], j1 = bl.hi[i - bl.i0];
        if (j0 >= j1) continue;
        uint32_t* t = words.data() + bl.at(i, j0);
        const uint32_t n = j1 - j0;
        for (uint32_t q = 0; q < n; ++q) {
          const int64_t dz = int64_t(t[q]) - k;
          b.f[q] = t[q] >= kOutside ? kInfD : dz * dz;  // within the cap (the z pass)
        }
        if (!envelope<kWide>(int(n), b)) continue;  // no seed within the cap on this line: the words stay kNoSeed
        // Sources' rows first: the envelope's source p may be a word that is rewritten before q reads it.
        uint32_t* row_of_source = b.nearest.data();
        for (uint32_t q = 0; q < n; ++q) row_of_source[q] = t[q] < kOutside ? j0 + q + t[q] * ny : kNoSeed;
        for (uint32_t q = 0; q < n; ++q)
          if (t[q] != kOutside) t[q] = row_of_source[uint32_t(b.src[q])];
        changed = true;
      }
      if (!changed) continue;
      for (uint32_t j = bl.q0; j < bl.q1; ++j) {
        const RowSpan sp = span_of(region, row0 + j, nx);
        const uint32_t a = uint32_t(std::max(sp.lo, int(bl.i0))), c = uint32_t(std::min(sp.hi, int(bl.i1)));
        AliasU32* dst = ids + (row0 + j) * nx;
        for (uint32_t i = a; i < c; ++i) dst[i] = words[bl.at(i, j)];
      }
    }
  });

  // x: each row in place, under the caller's cap, then to the caller. A word in: its seed's row.
  const DivideBy z_of(ny);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(ny) * nz, 16), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    b.resize(nx);
    for (size_t row = r.begin(); row != r.end(); ++row) {
      const RowSpan sp = span_of(region, row, nx);
      if (sp.lo >= sp.hi) continue;
      const EdtRow view{uint32_t(row % ny), uint32_t(row / ny), uint32_t(sp.lo), uint32_t(sp.hi)};
      const AliasU32* w = ids + row * nx + sp.lo;
      const uint32_t n = view.hi - view.lo;
      bool any = false;
      for (uint32_t q = 0; q < n; ++q) {
        const uint32_t sr = w[q];
        if (sr == kNoSeed) {
          b.d[q] = kInfD;
          continue;
        }
        const uint32_t sz = z_of(sr), sy = sr - sz * ny;
        const int64_t dy = int64_t(sy) - view.j, dz = int64_t(sz) - view.k;
        b.d[q] = dy * dy + dz * dz;
        any = true;
      }
      int64_t line_cap = -1;
      if (any) line_cap = std::min(cap2, last.cap2(view, b.d.data()));
      for (uint32_t q = 0; q < n; ++q) b.f[q] = b.d[q] > line_cap ? kInfD : b.d[q];
      if (!any || !envelope<kWide>(int(n), b)) {
        std::fill(b.nearest.begin(), b.nearest.begin() + n, kNoSeed);
        std::fill(b.d.begin(), b.d.begin() + n, kInfD);
      } else {
        // The seed's id: its position among its row's seeds (ascending voxel indices); runs of voxels share one.
        int last_src = -1;
        uint32_t id = kNoSeed;
        for (uint32_t q = 0; q < n; ++q) {
          const int p = b.src[q];
          if (p != last_src) {
            const size_t sr = w[p], v = sr * nx + view.lo + uint32_t(p);
            const auto first = seeds.begin() + ptrdiff_t(row_start[sr]), end = seeds.begin() + ptrdiff_t(row_start[sr + 1]);
            const auto at = std::lower_bound(first, end, uint64_t(v));
            assert(at != end && *at == v && "a row's packed seed is one of its seeds");
            id = uint32_t(at - seeds.begin());
            last_src = p;
          }
          b.nearest[q] = id;
        }
      }
      last.finish(view, b.nearest.data(), b.d.data());
    }
  });
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                      int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
  // Squared distances reach 3 D^2 and the envelope's cross products 8 D^3 (D the longest side): 64 bits hold
  // them up to D = 2^19.
  assert(seeds.size() < kNoSeed && "seed ids must leave room for kNoSeed");
  assert(size_t(g.ny) * g.nz < kOutside && "packed seed rows must leave room for kOutside and kNoSeed");
  const uint32_t longest = std::max({g.nx, g.ny, g.nz});
  if (longest <= (1u << 19))
    transform<false>(g, seeds, row_start, cap2, ids, last, region);
  else
    transform<true>(g, seeds, row_start, cap2, ids, last, region);
}

}  // namespace voxshell
