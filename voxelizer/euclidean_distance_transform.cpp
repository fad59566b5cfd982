#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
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
  void resize(size_t n) {
    if (f.size() >= n) return;
    f.resize(n);
    d.resize(n);
    g.resize(n);
    ft.resize(n);
    out_ft.resize(n);
    v.resize(n);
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

// A block: up to kEdtBlock neighbouring lines along y (of one z-plane) or along z (of one y-row), gathered into
// line-major arrays, so that the strided grid is read and written a row segment of the block at a time.
struct Block {
  uint32_t i0, i1, q0, q1;                // lines i in [i0, i1), voxels q in [q0, q1) along them
  uint32_t lo[kEdtBlock], hi[kEdtBlock];  // each line's voxels in the region (a hull)
  size_t at(uint32_t i, uint32_t q) const { return size_t(i - i0) * (q1 - q0) + (q - q0); }
};
constexpr uint32_t kOutside = 0xFFFFFFFEu;  // a gathered word outside the region

struct BlockBuffers {
  std::vector<uint32_t> ids, nearest;
  std::vector<int64_t> f, d;
  void resize(size_t n) {
    if (ids.size() >= n) return;
    ids.resize(n);
    nearest.resize(n);
    f.resize(n);
    d.resize(n);
  }
};

// The block's extents; false if none of its lines meets the region. row_of(q): the row that voxel q of the
// lines lies in.
template <class RowOf>
bool block_extents(const std::vector<RowSpan>* region, uint32_t len, RowOf row_of, Block& bl) {
  const uint32_t w = bl.i1 - bl.i0;
  if (!region) {
    std::fill(bl.lo, bl.lo + w, 0u), std::fill(bl.hi, bl.hi + w, len);
    bl.q0 = 0, bl.q1 = len;
    return len > 0;
  }
  std::fill(bl.lo, bl.lo + w, len), std::fill(bl.hi, bl.hi + w, 0u);
  bl.q0 = len, bl.q1 = 0;
  for (uint32_t q = 0; q < len; ++q) {
    const RowSpan& sp = (*region)[row_of(q)];
    const uint32_t a = uint32_t(std::max(sp.lo, int(bl.i0))), b = uint32_t(std::min(sp.hi, int(bl.i1)));
    if (a >= b) continue;
    bl.q0 = std::min(bl.q0, q), bl.q1 = q + 1;
    for (uint32_t i = a; i < b; ++i) {
      bl.lo[i - bl.i0] = std::min(bl.lo[i - bl.i0], q);
      bl.hi[i - bl.i0] = q + 1;
    }
  }
  return bl.q0 < bl.q1;
}

// Copies the block's region words into out (kOutside elsewhere), or back when `back`. word(q): the address of
// line i0's voxel q, which the other lines follow at unit stride.
template <bool kBack, class RowOf, class Word>
void block_copy(const std::vector<RowSpan>* region, uint32_t nx, RowOf row_of, Word word, const Block& bl,
                uint32_t* out) {
  if (!kBack) std::fill(out, out + size_t(bl.i1 - bl.i0) * (bl.q1 - bl.q0), kOutside);
  for (uint32_t q = bl.q0; q < bl.q1; ++q) {
    const RowSpan sp = region ? (*region)[row_of(q)] : RowSpan{0, int(nx)};
    const uint32_t a = uint32_t(std::max(sp.lo, int(bl.i0))), b = uint32_t(std::min(sp.hi, int(bl.i1)));
    AliasU32* w = word(q);
    for (uint32_t i = a; i < b; ++i) {
      if (kBack)
        w[i - bl.i0] = out[bl.at(i, q)];
      else
        out[bl.at(i, q)] = w[i - bl.i0];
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
  tbb::enumerable_thread_specific<BlockBuffers> block_buffers;
  auto parabola = [&](uint32_t id, int64_t px, int64_t py, int64_t pz) {
    if (id >= kOutside) return kInfD;  // kOutside or kNoSeed
    const SeedXyz& c = xyz[id];
    const int64_t dx = c.x - px, dy = c.y - py, dz = c.z - pz, d2 = dx * dx + dy * dy + dz * dz;
    return d2 > cap2 ? kInfD : d2;
  };
  const uint32_t chunks = (nx + kEdtBlock - 1) / kEdtBlock;
  // y: lines (i, *, k), a block of neighbours in x at a time.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(chunks) * nz, 1), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    BlockBuffers& bb = block_buffers.local();
    b.resize(ny);
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t k = uint32_t(task / chunks);
      Block bl;
      bl.i0 = uint32_t(task % chunks) * kEdtBlock, bl.i1 = std::min(nx, bl.i0 + kEdtBlock);
      const size_t row0 = size_t(k) * ny;
      auto row_of = [&](uint32_t j) { return row0 + j; };
      auto word = [&](uint32_t j) { return ids + bl.i0 + size_t(j) * nx + size_t(k) * plane; };
      if (!block_extents(region, ny, row_of, bl)) continue;
      bb.resize(size_t(bl.i1 - bl.i0) * (bl.q1 - bl.q0));
      block_copy<false>(region, nx, row_of, word, bl, bb.ids.data());
      bool changed = false;
      for (uint32_t i = bl.i0; i < bl.i1; ++i) {
        const uint32_t j0 = bl.lo[i - bl.i0], j1 = bl.hi[i - bl.i0];
        if (j0 >= j1) continue;
        uint32_t* t = bb.ids.data() + bl.at(i, j0);
        bool any = false;
        for (uint32_t q = 0; q < j1 - j0; ++q) {
          b.ft[q] = t[q];
          b.f[q] = parabola(t[q], i, j0 + q, k);
          any |= b.f[q] != kInfD;
        }
        if (!any) continue;  // nothing to spread along this line: its words hold no seed within the cap
        envelope<kWide>(int(j1 - j0), b);
        for (uint32_t q = 0; q < j1 - j0; ++q)
          if (t[q] != kOutside) t[q] = b.out_ft[q];
        changed = true;
      }
      if (changed) block_copy<true>(region, nx, row_of, word, bl, bb.ids.data());
    }
  });
  // z: lines (i, j, *), a block of neighbours in x at a time, each line under the caller's cap, then the block to
  // the caller.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(chunks) * ny, 1), [&](const tbb::blocked_range<size_t>& r) {
    LineBuffers& b = buffers.local();
    BlockBuffers& bb = block_buffers.local();
    b.resize(nz);
    int64_t caps[kEdtBlock];
    for (size_t task = r.begin(); task != r.end(); ++task) {
      const uint32_t j = uint32_t(task / chunks);
      Block bl;
      bl.i0 = uint32_t(task % chunks) * kEdtBlock, bl.i1 = std::min(nx, bl.i0 + kEdtBlock);
      auto row_of = [&](uint32_t k) { return j + size_t(k) * ny; };
      auto word = [&](uint32_t k) { return ids + bl.i0 + size_t(j) * nx + size_t(k) * plane; };
      if (!block_extents(region, nz, row_of, bl)) continue;
      const size_t cells = size_t(bl.i1 - bl.i0) * (bl.q1 - bl.q0);
      bb.resize(cells);
      block_copy<false>(region, nx, row_of, word, bl, bb.ids.data());
      std::fill(bb.f.begin(), bb.f.begin() + ptrdiff_t(cells), kInfD);
      std::fill(bb.nearest.begin(), bb.nearest.begin() + ptrdiff_t(cells), kNoSeed);
      std::fill(bb.d.begin(), bb.d.begin() + ptrdiff_t(cells), kInfD);
      for (uint32_t i = bl.i0; i < bl.i1; ++i)
        for (uint32_t k = bl.lo[i - bl.i0]; k < bl.hi[i - bl.i0]; ++k)
          bb.f[bl.at(i, k)] = parabola(bb.ids[bl.at(i, k)], i, j, k);
      const EdtBlock view{j, bl.i0, bl.i1, bl.q0, bl.q1};
      last.cap2(view, bb.f.data(), caps);
      for (uint32_t i = bl.i0; i < bl.i1; ++i) {
        const uint32_t k0 = bl.lo[i - bl.i0], k1 = bl.hi[i - bl.i0];
        if (k0 >= k1) continue;
        const size_t line = bl.at(i, k0), n = k1 - k0;
        const int64_t line_cap = std::min(cap2, caps[i - bl.i0]);
        bool any = false;
        for (size_t q = 0; q < n; ++q) {
          b.ft[q] = bb.ids[line + q];
          b.f[q] = bb.f[line + q] > line_cap ? kInfD : bb.f[line + q];
          any |= b.f[q] != kInfD;
        }
        if (!any) continue;
        envelope<kWide>(int(n), b);
        for (size_t q = 0; q < n; ++q) {
          if (b.ft[q] == kOutside) continue;
          bb.nearest[line + q] = b.out_ft[q];
          bb.d[line + q] = b.d[q];
        }
      }
      last.finish(view, bb.nearest.data(), bb.d.data());
    }
  });
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                      int64_t cap2, AliasU32* ids, const EdtLastPass& last, const std::vector<RowSpan>* region) {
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
