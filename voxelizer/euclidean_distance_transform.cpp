#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "formats/grid_vector.h"

namespace voxshell {
namespace {

struct LineBuffers {
  // Squared distances are integers; the envelope's breakpoints are fractions num / den (den > 0) compared by
  // cross-multiplication in 128 bits, so the transform is exact with no division.
  std::vector<int64_t> f, d, g, z_num, z_den;  // g[q] = f[q] + q^2
  std::vector<uint32_t> ft, out_ft;
  std::vector<int> v;
  void resize(size_t n) {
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

constexpr int64_t kInfD = std::numeric_limits<int64_t>::max();

// a / b <= c / d for b, d > 0.
inline bool frac_le(int64_t a, int64_t b, int64_t c, int64_t d) { return __int128(a) * d <= __int128(c) * b; }

// 1D: d[q] = min_p (q-p)^2 + f[p] (f = kInfD: no seed), and the feature of the minimizing p.
void envelope(int n, LineBuffers& b) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (b.f[q] == kInfD) continue;
    b.g[q] = b.f[q] + int64_t(q) * q;
    while (k >= 0) {
      // Intersection of the parabolas from v[k] and q: s = (g[q] - g[p]) / (2 (q - p)).
      const int p = b.v[k];
      const int64_t num = b.g[q] - b.g[p], den = 2 * int64_t(q - p);
      if (k > 0 && frac_le(num, den, b.z_num[k], b.z_den[k])) {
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
    while (j < k && !frac_le(q, 1, b.z_num[j + 1], b.z_den[j + 1])) ++j;  // z[j + 1] < q
    const int p = b.v[j];
    b.d[q] = int64_t(q - p) * (q - p) + b.f[p];
    b.out_ft[q] = b.ft[p];
  }
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, std::vector<uint32_t>& seed_of, GridVector<uint32_t>* dist2_out) {
  const size_t n = g.count();
  // Squared voxel distances, exact integers, saturated at kFar (kNoDistance: no seed yet).
  GridVector<uint32_t> local;
  GridVector<uint32_t>& d2 = dist2_out ? *dist2_out : local;
  d2.resize(n);
  const int64_t strides[3] = {1, int64_t(g.nx), int64_t(g.nx) * g.ny};
  const int dims[3] = {int(g.nx), int(g.ny), int(g.nz)};
  tbb::enumerable_thread_specific<LineBuffers> buffers;
  for (int axis = 0; axis < 3; ++axis) {
    // Consecutive lines are neighbours along the lowest other axis, so that a block of lines shares cache lines.
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const int len = dims[axis];
    const size_t lines = size_t(dims[a1]) * dims[a2];
    tbb::parallel_for(tbb::blocked_range<size_t>(0, lines, 64), [&](const tbb::blocked_range<size_t>& r) {
      LineBuffers& b = buffers.local();
      b.resize(size_t(len));
      for (size_t line = r.begin(); line != r.end(); ++line) {
        const int64_t u = int64_t(line % dims[a1]), w = int64_t(line / dims[a1]);
        const int64_t base = u * strides[a1] + w * strides[a2];
        const int64_t s = strides[axis];
        if (axis == 0) {
          // First pass: f is 0 at seeds and infinite elsewhere, so the envelope is the nearest seed along the
          // row, found by two sweeps (rows are contiguous).
          uint32_t* row = seed_of.data() + base;
          uint32_t* out = d2.data() + base;
          int last = -1;
          for (int q = 0; q < len; ++q) {
            if (row[q] != kNoSeed) last = q;
            b.v[q] = last;
          }
          last = -1;
          for (int q = len - 1; q >= 0; --q) {
            if (row[q] != kNoSeed) last = q;
            int p = b.v[q];
            if (last >= 0 && (p < 0 || last - q < q - p)) p = last;
            b.out_ft[q] = p < 0 ? kNoSeed : row[p];
            out[q] = p < 0 ? kNoDistance : uint32_t(std::min<uint64_t>(uint64_t(q - p) * uint64_t(q - p), kFar));
          }
          for (int q = 0; q < len; ++q) row[q] = b.out_ft[q];
          continue;
        }
        bool any = false;
        for (int q = 0; q < len; ++q) {
          const size_t v = size_t(base + q * s);
          b.f[q] = d2[v] == kNoDistance ? kInfD : int64_t(d2[v]);
          b.ft[q] = seed_of[v];
          any |= d2[v] != kNoDistance;
        }
        if (!any) continue;  // nothing to spread along this line
        envelope(len, b);
        for (int q = 0; q < len; ++q) {
          const size_t v = size_t(base + q * s);
          d2[v] = b.d[q] == kInfD ? kNoDistance : uint32_t(std::min<int64_t>(b.d[q], kFar));
          seed_of[v] = b.out_ft[q];
        }
      }
    });
  }

}

}  // namespace voxshell
