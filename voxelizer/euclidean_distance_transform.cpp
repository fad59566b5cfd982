#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace voxshell {
namespace {

constexpr int64_t kInfD = kEdtInf;

struct LineBuffers {
  // Squared distances are integers; the envelope's breakpoints are fractions num / den (den > 0) compared by
  // cross-multiplication (in 128 bits when the grid is large enough for 64 to overflow), so the transform is
  // exact with no division.
  std::vector<int64_t> f, d, g, z_num, z_den;  // g[q] = f[q] + q^2
  std::vector<uint32_t> ft, out_ft;
  std::vector<int> v;
  std::vector<uint8_t> in;  // the voxel is in the region
  void resize(size_t n) {
    if (f.size() >= n) return;
    f.resize(n);
    d.resize(n);
    g.resize(n);
    ft.resize(n);
    out_ft.resize(n);
    v.resize(n);
    in.resize(n);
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

// 1D: d[q] = min_p (q-p)^2 + f[p] (f = kInfD: no seed), and the feature of the minimizing p.
template <bool kWide>
void envelope(int n, LineBuffers& b) {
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
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      b.d[q] = kInfD;
      b.out_ft[q] = kNoSeed;
    }
    return;
  }
  // z[k + 1] is +infinity.
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && !frac_le<kWide>(q, 1, b.z_num[j + 1], b.z_den[j + 1])) ++j;  // z[j + 1] < q
    const int p = b.v[j];
    b.d[q] = int64_t(q - p) * (q - p) + b.f[p];
    b.out_ft[q] = b.ft[p];
  }
}

struct SeedXyz {
  int32_t x, y, z;
};

// Voxels [lo[i - i0], hi[i - i0]) of the lines i in [i0, i1) that cross rows row(0) .. row(len - 1) (the lines
// along y of one z-plane, or along z of one y-row): the lines' first and last voxels in the region.
constexpr uint32_t kChunk = 64;
template <class RowOf>
void line_extents(const std::vector<RowSpan>& region, uint32_t i0, uint32_t i1, uint32_t len, RowOf row_of,
                  uint32_t* lo, uint32_t* hi) {
  std::fill(lo, lo + (i1 - i0), len);
  std::fill(hi, hi + (i1 - i0), 0u);
  for (uint32_t q = 0; q < len; ++q) {
    const RowSpan& sp = region[row_of(q)];
    const uint32_t a = uint32_t(std::max(sp.lo, int(i0))), b = uint32_t(std::min(sp.hi, int(i1)));
    for (uint32_t i = a; i < b; ++i) {
      lo[i - i0] = std::min(lo[i - i0], q);
      hi[i - i0] = q + 1;
    }
  }
}

template <bool kWide>
void transform(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
               int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  const size_t plane = size_t(nx) * ny;
  std::vector<SeedXyz> xyz(seeds.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, seeds.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t s = r.begin(); s != r.end(); ++s) {
      const uint64_t v = seeds[s];
      xyz[s] = {int32_t(v % nx), int32_t(v / nx % ny), int32_t(v / plane)};
    }
  });
  auto in_region = [&](size_t row, uint32_t i) { return !region || (*region)[row].contains(int(i)); };

  // x: the nearest seed along each row, from the row's sorted seeds (ties to the left); none beyond the cap.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(ny) * nz, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      AliasU32* out = ids + row * nx;
      const RowSpan sp = region ? (*region)[row] : RowSpan{0, int(nx)};
      if (sp.lo >= sp.hi) continue;
      const size_t s0 = row_start[row], s1 = row_start[row + 1];
      if (s0 == s1) {
        std::fill(out + sp.lo, out + sp.hi, kNoSeed);
        continue;
      }
      size_t s = s0;
      for (uint32_t q = uint32_t(sp.lo); q < uint32_t(sp.hi); ++q) {
        // Advance while the next seed is at least as near (strictly nearer: ties stay left).
        while (s + 1 < s1 && int64_t(xyz[s + 1].x) - q < int64_t(q) - xyz[s].x) ++s;
        const int64_t dx = int64_t(xyz[s].x) - q;
        out[q] = dx * dx > cap2 ? kNoSeed : uint32_t(s);
      }
    }
  });

  tbb::enumerable_thread_specific<LineBuffers> buffers;
  auto parabola = [&](uint32_t id, int64_t px, int64_t py, int64_t pz) {
    if (id == kNoSeed) return kInfD;
    const SeedXyz& c = xyz[id];
    const int64_t dx = c.x - px, dy = c.y - py, dz = c.z - pz, d2 = dx * dx + dy * dy + dz * dz;
    return d2 > cap2 ? kInfD : d2;
  };
  const uint32_t chunks = (nx + kChunk - 1) / kChunk;
  // y: lines (i, *, k), a chunk of neighbours in x at a time, so that they share cache lines.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(chunks) * nz, 1), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    b.resize(ny);
    uint32_t lo[kChunk], hi[kChunk];
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t k = uint32_t(task / chunks), i0 = uint32_t(task % chunks) * kChunk,
                     i1 = std::min(nx, i0 + kChunk);
      const size_t row0 = size_t(k) * ny;
      if (region)
        line_extents(*region, i0, i1, ny, [&](uint32_t j) { return row0 + j; }, lo, hi);
      else
        std::fill(lo, lo + kChunk, 0u), std::fill(hi, hi + kChunk, ny);
      for (uint32_t i = i0; i < i1; ++i) {
        const uint32_t j0 = lo[i - i0], j1 = hi[i - i0];
        if (j0 >= j1) continue;
        AliasU32* base = ids + i + size_t(k) * plane;
        bool any = false;
        for (uint32_t j = j0; j < j1; ++j) {
          const uint32_t q = j - j0;
          b.in[q] = in_region(row0 + j, i);
          if (!b.in[q]) {
            b.f[q] = kInfD;
            continue;
          }
          const uint32_t id = base[size_t(j) * nx];
          b.ft[q] = id;
          b.f[q] = parabola(id, i, j, k);
          any |= b.f[q] != kInfD;
        }
        if (!any) continue;  // nothing to spread along this line: its words hold no seed within the cap
        envelope<kWide>(int(j1 - j0), b);
        for (uint32_t j = j0; j < j1; ++j)
          if (b.in[j - j0]) base[size_t(j) * nx] = b.out_ft[j - j0];
      }
    }
  });
  // z: lines (i, j, *), each under the caller's cap, then to the caller.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(chunks) * ny, 1), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    b.resize(nz);
    uint32_t lo[kChunk], hi[kChunk];
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t j = uint32_t(task / chunks), i0 = uint32_t(task % chunks) * kChunk,
                     i1 = std::min(nx, i0 + kChunk);
      if (region)
        line_extents(*region, i0, i1, nz, [&](uint32_t k) { return j + size_t(k) * ny; }, lo, hi);
      else
        std::fill(lo, lo + kChunk, 0u), std::fill(hi, hi + kChunk, nz);
      for (uint32_t i = i0; i < i1; ++i) {
        const uint32_t k0 = lo[i - i0], k1 = hi[i - i0], n = k1 - k0;
        if (k0 >= k1) continue;
        const AliasU32* base = ids + i + size_t(j) * nx;
        for (uint32_t k = k0; k < k1; ++k) {
          const uint32_t q = k - k0;
          b.in[q] = in_region(j + size_t(k) * ny, i);
          if (!b.in[q]) {
            b.f[q] = kInfD;
            continue;
          }
          const uint32_t id = base[size_t(k) * plane];
          b.ft[q] = id;
          b.f[q] = parabola(id, i, j, k);
        }
        const int64_t line_cap = std::min(cap2, last.cap2(i, j, k0, k1, b.f.data()));
        bool any = false;
        for (uint32_t q = 0; q < n; ++q) {
          if (b.f[q] > line_cap) b.f[q] = kInfD;
          any |= b.f[q] != kInfD;
        }
        if (any) {
          envelope<kWide>(int(n), b);
          for (uint32_t q = 0; q < n; ++q)
            if (!b.in[q]) b.out_ft[q] = kNoSeed, b.d[q] = kInfD;
        } else {
          std::fill(b.out_ft.begin(), b.out_ft.begin() + n, kNoSeed);
          std::fill(b.d.begin(), b.d.begin() + n, kInfD);
        }
        last.finish(i, j, k0, k1, b.out_ft.data(), b.d.data());
      }
    }
  });
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                      int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
  // Squared distances reach 3 D^2 and the envelope's cross products 8 D^3 (D the longest side): 64 bits hold
  // them up to D = 2^19.
  const uint32_t longest = std::max({g.nx, g.ny, g.nz});
  if (longest <= (1u << 19))
    transform<false>(g, seeds, row_start, cap2, ids, last, region);
  else
    transform<true>(g, seeds, row_start, cap2, ids, last, region);
}

}  // namespace voxshell
