// Per-voxel working state shared by the offline stages.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/grid_vector.h"
#include "voxelizer/grid.h"

namespace voxshell {

enum VoxelState : uint8_t {
  kOpen = 0,      // not reached by the exterior flood fill (interior once the fill is done)
  kSurface = 1,   // touched by a triangle
  kExterior = 2,  // reached from the grid border
};

// One VoxelState per voxel, x fastest.
using VoxelStates = GridVector<uint8_t>;

// The first index in [lo, hi) whose state is not v (hi if none), and the last plus one in [lo, hi) (lo if
// none): eight bytes a step, for rows that are mostly one state.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "first_not() reads the lowest address as the lowest byte");
inline int first_not(const uint8_t* s, int lo, int hi, uint8_t v) {
  const uint64_t pattern = 0x0101010101010101ull * v;
  for (; lo + 8 <= hi; lo += 8) {
    uint64_t w;
    std::memcpy(&w, s + lo, 8);
    if (w != pattern) return lo + __builtin_ctzll(w ^ pattern) / 8;  // little-endian: the lowest byte first
  }
  while (lo < hi && s[lo] == v) ++lo;
  return lo;
}
inline int last_not_end(const uint8_t* s, int lo, int hi, uint8_t v) {
  const uint64_t pattern = 0x0101010101010101ull * v;
  for (; hi - 8 >= lo; hi -= 8) {
    uint64_t w;
    std::memcpy(&w, s + hi - 8, 8);
    if (w != pattern) return hi - 8 + (63 - __builtin_clzll(w ^ pattern)) / 8 + 1;
  }
  while (hi > lo && s[hi - 1] == v) --hi;
  return hi;
}

// n voxels, every one kOpen (filled in parallel).
VoxelStates open_states(size_t n);

// How many of in[0 .. n) equal value (vectorised for the CPU at hand).
size_t count_equal(const uint8_t* in, size_t n, uint8_t value);

// Fill states to voxel classes (vs_voxel_class), in place: kOpen is interior, kSurface surface, kExterior
// exterior. counts[c] receives how many of the n voxels are of class c.
void classify_in_place(uint8_t* state, size_t n, uint64_t counts[3]);

// The same for a whole grid, in parallel.
void classify_grid(VoxelStates& state, uint64_t counts[3]);

// The same for one row of nx voxels whose voxels outside `span` are all exterior (the distance passes' spans
// hold every voxel that is not): those are written as exterior without being read. counts[c] += the row's.
void classify_row(uint8_t* row, uint32_t nx, RowSpan span, uint64_t counts[3]);

// The surface voxels as the seeds of the distance passes: seeds, their indices in raster order; row_start
// (ny * nz + 1 entries), so that row j + k * ny holds seeds[row_start[row] .. row_start[row + 1]).
// solid (optional): each row's span of voxels that are not exterior (flood_fill_exterior()); only those are
// read.
void surface_seeds(const GridSpec& g, const VoxelStates& state, std::vector<uint64_t>& seeds,
                   std::vector<size_t>& row_start, const std::vector<RowSpan>* solid = nullptr);

// Every row's voxels within Chebyshev distance w of a voxel in one of the spans `in` (one per row, lo >= hi:
// none), rounded out to one span per row ({0, 0}: none).
std::vector<RowSpan> grow_row_spans(const GridSpec& g, const std::vector<RowSpan>& in, int w);

// For every row (j + k * ny), the voxels within Chebyshev distance w of a voxel that is not exterior, rounded
// out to one stretch per row (empty where there is none): the region the distance passes need. solid
// (optional): each row's own such voxels (flood_fill_exterior()), which spares a pass over the states.
std::vector<RowSpan> solid_row_spans(const GridSpec& g, const VoxelStates& state, int w,
                                     const std::vector<RowSpan>* solid = nullptr);

}  // namespace voxshell
