#include "voxelizer/voxel_state.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstring>

#include "runtime/src/simd_dispatch.h"
#include "voxelizer/grid.h"
#include "voxshell/voxmap.h"

namespace voxshell {

// A restrict pointer and a count by value: uint8_t loads may alias anything, and would otherwise keep the
// compiler from vectorising.
VOXSHELL_WIDE_CLONES
size_t count_equal(const uint8_t* __restrict in, size_t n, uint8_t value) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i) c += in[i] == value;
  return c;
}

VoxelStates open_states(size_t n) {
  VoxelStates state(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    std::memset(state.data() + r.begin(), kOpen, r.size());
  });
  return state;
}

static_assert(kOpen == 0 && kSurface == 1 && kExterior == 2 && VS_VOXEL_EXTERIOR == 0 &&
                  VS_VOXEL_SURFACE == 1 && VS_VOXEL_INTERIOR == 2,
              "class = 2 - state");
VOXSHELL_WIDE_CLONES
void classify_in_place(uint8_t* __restrict state, size_t n, uint64_t counts[3]) {
  uint64_t surface = 0, exterior = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t s = state[i];
    state[i] = uint8_t(2 - s);
    surface += s == kSurface;
    exterior += s == kExterior;
  }
  counts[VS_VOXEL_SURFACE] = surface;
  counts[VS_VOXEL_EXTERIOR] = exterior;
  counts[VS_VOXEL_INTERIOR] = n - surface - exterior;
}

void classify_grid(VoxelStates& state, uint64_t counts[3]) {
  std::atomic<uint64_t> total[3] = {0, 0, 0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, state.size(), 1 << 16),
                    [&](const tbb::blocked_range<size_t>& r) {
                      uint64_t local[3];
                      classify_in_place(state.data() + r.begin(), r.size(), local);
                      for (int c = 0; c < 3; ++c) total[c].fetch_add(local[c], std::memory_order_relaxed);
                    });
  for (int c = 0; c < 3; ++c) counts[c] = total[c].load();
}

void classify_row(uint8_t* row, uint32_t nx, RowSpan span, uint64_t counts[3]) {
  const int s0 = std::min(span.lo, int(nx)), s1 = std::max(span.hi, s0);
  uint64_t c[3];
  classify_in_place(row + s0, size_t(s1 - s0), c);
  std::memset(row, VS_VOXEL_EXTERIOR, size_t(s0));
  std::memset(row + s1, VS_VOXEL_EXTERIOR, nx - size_t(s1));
  c[VS_VOXEL_EXTERIOR] += nx - size_t(s1 - s0);
  for (int q = 0; q < 3; ++q) counts[q] += c[q];
}

void surface_seeds(const GridSpec& g, const VoxelStates& state, std::vector<uint64_t>& seeds,
                   std::vector<size_t>& row_start, const std::vector<RowSpan>* solid) {
  const size_t rows = size_t(g.ny) * g.nz;
  row_start.assign(rows + 1, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      const RowSpan sp = solid ? (*solid)[row] : RowSpan{0, int(g.nx)};
      if (sp.lo < sp.hi)
        row_start[row + 1] = count_equal(state.data() + row * g.nx + sp.lo, size_t(sp.hi - sp.lo), kSurface);
    }
  });
  for (size_t row = 0; row < rows; ++row) row_start[row + 1] += row_start[row];
  seeds.resize(row_start.back());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      size_t pos = row_start[row];
      const size_t end = row_start[row + 1];
      const uint8_t* st = state.data() + row * g.nx;
      // Rows without surface voxels (most) are not read; memchr jumps the runs between surface voxels.
      const uint8_t* at = st + (solid ? (*solid)[row].lo : 0);
      for (; pos < end; ++at) {
        at = static_cast<const uint8_t*>(std::memchr(at, kSurface, size_t(st + g.nx - at)));
        seeds[pos++] = row * g.nx + uint64_t(at - st);
      }
    }
  });
}

std::vector<RowSpan> grow_row_spans(const GridSpec& g, const std::vector<RowSpan>& in, int w) {
  const int nx = int(g.nx), ny = int(g.ny), nz = int(g.nz);
  std::vector<RowSpan> tmp(in.size()), out(in.size());
  // The union over a square of rows, as a union along j then one along k.
  auto widen = [&](const std::vector<RowSpan>& from, std::vector<RowSpan>& to, bool along_k) {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, from.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t row = r.begin(); row != r.end(); ++row) {
            const int j = int(row % size_t(ny)), k = int(row / size_t(ny));
            RowSpan u{nx, 0};
            const int c = along_k ? k : j, len = along_k ? nz : ny;
            for (int q = std::max(0, c - w); q <= std::min(len - 1, c + w); ++q) {
              const RowSpan& o = from[along_k ? size_t(j) + size_t(q) * ny : size_t(q) + size_t(k) * ny];
              if (o.lo < o.hi) u.lo = std::min(u.lo, o.lo), u.hi = std::max(u.hi, o.hi);
            }
            to[row] = u;
          }
        });
  };
  widen(in, tmp, false);
  widen(tmp, out, true);
  for (RowSpan& sp : out)
    sp = sp.lo < sp.hi ? RowSpan{std::max(0, sp.lo - w), std::min(nx, sp.hi + w)} : RowSpan{0, 0};
  return out;
}

std::vector<RowSpan> solid_row_spans(const GridSpec& g, const VoxelStates& state, int w,
                                     const std::vector<RowSpan>* solid) {
  if (solid) return grow_row_spans(g, *solid, w);
  const int nx = int(g.nx);
  std::vector<RowSpan> own(size_t(g.ny) * g.nz);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, own.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      const uint8_t* s = state.data() + row * size_t(nx);
      const int lo = first_not(s, 0, nx, kExterior), hi = last_not_end(s, lo, nx, kExterior);
      own[row] = lo < hi ? RowSpan{lo, hi} : RowSpan{nx, 0};
    }
  });
  return grow_row_spans(g, own, w);
}

}  // namespace voxshell
