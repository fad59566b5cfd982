#include "voxelizer/euclidean_distance_transform.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace voxshell {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct LineBuffers {
  std::vector<double> f, d, z;  // double: f + q^2 exceeds float's exact integers on large grids
  std::vector<uint32_t> ft, out_ft;
  std::vector<int> v;
  void resize(size_t n) {
    f.resize(n);
    d.resize(n);
    ft.resize(n);
    out_ft.resize(n);
    v.resize(n);
    z.resize(n + 1);
  }
};

// 1D: d[q] = min_p (q-p)^2 + f[p], and the feature of the minimizing p.
void envelope(int n, LineBuffers& b) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (b.f[q] == kInf) continue;
    const double fq = b.f[q] + double(q) * q;
    while (k >= 0) {
      const int p = b.v[k];
      const double s = (fq - (b.f[p] + double(p) * p)) / (2.0 * double(q - p));
      if (s <= b.z[k]) {
        --k;
      } else {
        ++k;
        b.v[k] = q;
        b.z[k] = s;
        break;
      }
    }
    if (k < 0) {
      k = 0;
      b.v[0] = q;
      b.z[0] = -kInf;
    }
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      b.d[q] = kInf;
      b.out_ft[q] = kNoSeed;
    }
    return;
  }
  b.z[k + 1] = kInf;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (b.z[j + 1] < double(q)) ++j;
    const int p = b.v[j];
    b.d[q] = double(q - p) * double(q - p) + b.f[p];
    b.out_ft[q] = b.ft[p];
  }
}

}  // namespace

void edt_nearest_seed(const GridSpec& g, std::vector<uint32_t>& seed_of, std::vector<float>* dist2_out) {
  const size_t n = g.count();
  std::vector<float> d2(n);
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
          float* out = d2.data() + base;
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
            out[q] = p < 0 ? std::numeric_limits<float>::infinity() : float(q - p) * float(q - p);
          }
          for (int q = 0; q < len; ++q) row[q] = b.out_ft[q];
          continue;
        }
        for (int q = 0; q < len; ++q) {
          const size_t v = size_t(base + q * s);
          b.f[q] = d2[v];
          b.ft[q] = seed_of[v];
        }
        envelope(len, b);
        for (int q = 0; q < len; ++q) {
          const size_t v = size_t(base + q * s);
          d2[v] = float(b.d[q]);
          seed_of[v] = b.out_ft[q];
        }
      }
    });
  }
  if (dist2_out) *dist2_out = std::move(d2);
}

}  // namespace voxshell
