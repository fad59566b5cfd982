#include "voxelizer/chamfer_distance.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <thread>

#include "runtime/src/simd_dispatch.h"

namespace voxshell {
namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

struct Offset {
  int di, dj, dk;
  float w;
};

// Causal half of the mask: neighbours that come earlier in x-fastest raster order.
std::vector<Offset> forward_offsets(ChamferMask mask) {
  std::vector<Offset> out;
  const int r = mask == ChamferMask::kChamfer345 ? 1 : 2;
  for (int dk = -r; dk <= 0; ++dk)
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0))) continue;
        const int a = std::abs(di), b = std::abs(dj), c = std::abs(dk);
        if (mask == ChamferMask::kChamfer345) {
          const int n = a + b + c;
          out.push_back({di, dj, dk, n == 1 ? 1.0f : (n == 2 ? 4.0f / 3.0f : 5.0f / 3.0f)});
        } else {
          // Offsets that are multiples of a shorter one add nothing; keep the primitive ones.
          if (std::gcd(std::gcd(a, b), c) != 1) continue;
          out.push_back({di, dj, dk, float(std::sqrt(double(a * a + b * b + c * c)))});
        }
      }
  return out;
}

struct Rel {
  int64_t delta;  // offset of the neighbour's voxel
  int di, dj, dk;
  float w;
};

// One row of a pass, voxels [lo, hi): neighbours in finished rows first, then the one neighbour in this row
// as a scan. min is exact and order-free, so this gives the same bytes as voxel by voxel. The voxels whose
// neighbours all lie in the row's x range, [max(lo, reach), min(hi, nx - reach)), are taken W at a time: each
// voxel's running minimum stays in a register over all the neighbours (one load and one store of the row
// rather than one per neighbour), and the last group of W overlaps the one before it instead of a scalar
// tail: relaxing a voxel again with the same neighbours gives the same minimum. Spans are a few dozen voxels,
// so the per-neighbour loop of the plain form spent much of its time in loop set-up and tails.
template <int W>
struct Lanes {
  typedef float type __attribute__((vector_size(4 * W)));
};

template <int W>
inline void relax_group(float* __restrict row, const Rel* valid, int count, int i) {
  using V = typename Lanes<W>::type;
  V acc;
  std::memcpy(&acc, row + i, sizeof acc);
  for (int r = 0; r < count; ++r) {
    V s;
    std::memcpy(&s, row + i + valid[r].delta, sizeof s);
    s += valid[r].w;
    acc = s < acc ? s : acc;  // std::min(acc, s), lane by lane
  }
  std::memcpy(row + i, &acc, sizeof acc);
}

template <int W>
inline void relax_groups(float* row, const Rel* valid, int count, int a, int b) {
  int i = a;
  for (; i + W <= b; i += W) relax_group<W>(row, valid, count, i);
  if (i < b) relax_group<W>(row, valid, count, b - W);
}

VOXSHELL_WIDE_CLONES
void relax_row(float* row, const Rel* valid, int count, int reach, int lo, int hi, int nx, float step,
               bool forward) {
  const int a = std::max(lo, reach), b = std::min(hi, nx - reach);
  if (b - a >= 16)
    relax_groups<16>(row, valid, count, a, b);
  else if (b - a >= 4)
    relax_groups<4>(row, valid, count, a, b);
  else
    for (int i = a; i < b; ++i)
      for (int r = 0; r < count; ++r) row[i] = std::min(row[i], row[i + valid[r].delta] + valid[r].w);
  // The voxels at the ends of the grid's rows, whose neighbours are not all in the grid.
  for (int i = lo; i < hi; ++i) {
    if (i >= a && i < b) {
      i = b - 1;
      continue;
    }
    for (int r = 0; r < count; ++r)
      if (i + valid[r].di >= 0 && i + valid[r].di < nx)
        row[i] = std::min(row[i], row[i + valid[r].delta] + valid[r].w);
  }
  if (forward) {
    float prev = lo > 0 ? row[lo - 1] : HUGE_VALF;
    for (int i = lo; i < hi; ++i) prev = row[i] = std::min(row[i], prev + step);
  } else {
    float prev = hi < nx ? row[hi] : HUGE_VALF;
    for (int i = hi - 1; i >= lo; --i) prev = row[i] = std::min(row[i], prev + step);
  }
}

// One raster pass. Slice k needs slices k-1 .. k-r finished up to row j + r, so slices are handed round-robin
// to the threads of a pipeline: a thread starts row j of its slice once the previous slice has passed row j +
// r.
void pass(const GridSpec& g, float* d, const std::vector<Offset>& offs, bool forward, const RowSpan* spans) {
  const int nx = int(g.nx), ny = int(g.ny), nz = int(g.nz);
  const int64_t sy = nx, sz = int64_t(nx) * ny;
  int r = 0;
  float step = HUGE_VALF;  // weight of the in-row neighbour (-1, 0, 0)
  for (const auto& o : offs) {
    r = std::max(r, std::max(std::abs(o.di), std::abs(o.dj)));
    if (o.dj == 0 && o.dk == 0) {
      assert(o.di == -1);
      step = o.w;
    }
  }
  // rows_done[kk]: rows of the kk-th slice in pass order that are finished, a cache line each: neighbouring
  // slices belong to different threads, which would otherwise take the line from each other at every row.
  struct alignas(64) SliceRows {
    std::atomic<int> rows{0};
  };
  std::vector<SliceRows> rows_done(static_cast<size_t>(nz));
  constexpr int kPublish = 8;
  const int threads = std::max(1, std::min(tbb::this_task_arena::max_concurrency(), nz));
  auto worker = [&](int t) {
    std::vector<Rel> all, valid;
    for (const auto& o : offs) {
      const int di = forward ? o.di : -o.di, dj = forward ? o.dj : -o.dj, dk = forward ? o.dk : -o.dk;
      if (dj == 0 && dk == 0) continue;  // the in-row neighbour: the scan in relax_row()
      all.push_back({di + dj * sy + dk * sz, di, dj, dk, o.w});
    }
    valid.reserve(all.size());
    for (int kk = t; kk < nz; kk += threads) {
      const int k = forward ? kk : nz - 1 - kk;
      int seen = 0;  // rows of the previous slice known to be finished: the shared line is read only for more
      for (int jj = 0; jj < ny; ++jj) {
        if (kk > 0) {
          const int need = std::min(ny, jj + r + 1);
          for (int spins = 0; seen < need; ++spins) {
            seen = rows_done[size_t(kk - 1)].rows.load(std::memory_order_acquire);
            if (seen >= need) break;
            if (spins < 64)
              cpu_relax();
            else
              std::this_thread::yield();
          }
        }
        const int j = forward ? jj : ny - 1 - jj;
        float* row = d + j * sy + k * sz;
        const int lo = spans ? spans[j + int64_t(k) * ny].lo : 0,
                  hi = spans ? spans[j + int64_t(k) * ny].hi : nx;
        if (lo < hi) {
          // Rows at least r from the grid's faces in y and z have every neighbour row: one list for them all.
          const bool inner = j >= r && j < ny - r && k >= r && k < nz - r;
          const std::vector<Rel>* list = &all;
          if (!inner) {
            valid.clear();
            for (const Rel& v : all)
              if (j + v.dj >= 0 && j + v.dj < ny && k + v.dk >= 0 && k + v.dk < nz) valid.push_back(v);
            list = &valid;
          }
          relax_row(row, list->data(), int(list->size()), r, lo, hi, nx, step, forward);
        }
        // Published every kPublish rows: each store takes the line from the reading thread and each of its
        // reads takes it back, a transfer between cores that cost as much as a row's work when made per row.
        if ((jj + 1) % kPublish == 0 || jj + 1 == ny)
          rows_done[size_t(kk)].rows.store(jj + 1, std::memory_order_release);
      }
    }
  };
  // Dedicated threads: the pipeline's stages wait on each other, which a task scheduler must not be asked to
  // do.
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
}

}  // namespace

void chamfer_propagate(const GridSpec& grid, float* dist, ChamferMask mask,
                       const std::vector<RowSpan>* spans) {
  const auto offs = forward_offsets(mask);
  const RowSpan* s = spans ? spans->data() : nullptr;
  pass(grid, dist, offs, true, s);
  pass(grid, dist, offs, false, s);
}

}  // namespace voxshell
