#include "voxelizer/voxel_state.h"

#include <tbb/parallel_for.h>

#include "voxelizer/grid.h"
#include "voxelizer/simd_clones.h"

namespace voxshell {

// A restrict pointer and a count by value: uint8_t loads may alias anything, and would otherwise keep the
// compiler from vectorising.
VOXSHELL_WIDE_CLONES
size_t count_equal(const uint8_t* __restrict in, size_t n, uint8_t value) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i) c += in[i] == value;
  return c;
}

void surface_seeds(const GridSpec& g, const VoxelStates& state, std::vector<uint64_t>& seeds,
                   std::vector<size_t>& row_start) {
  const size_t rows = size_t(g.ny) * g.nz;
  row_start.assign(rows + 1, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row)
      row_start[row + 1] = count_equal(state.data() + row * g.nx, g.nx, kSurface);
  });
  for (size_t row = 0; row < rows; ++row) row_start[row + 1] += row_start[row];
  seeds.resize(row_start.back());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t row = r.begin(); row != r.end(); ++row) {
      size_t pos = row_start[row];
      const size_t end = row_start[row + 1];
      const uint8_t* st = state.data() + row * g.nx;
      for (uint32_t i = 0; pos < end; ++i)  // rows without surface voxels (most) are not read
        if (st[i] == kSurface) seeds[pos++] = row * g.nx + i;
    }
  });
}

}  // namespace voxshell
