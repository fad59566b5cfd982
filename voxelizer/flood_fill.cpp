#include "voxelizer/flood_fill.h"

#include "voxelizer/voxel_state.h"

namespace voxshell {

uint64_t flood_fill_exterior(const GridSpec& g, std::vector<uint8_t>& state) {
  const uint32_t nx = g.nx, ny = g.ny, nz = g.nz;
  const uint64_t sx = 1, sy = nx, sz = uint64_t(nx) * ny;
  std::vector<uint64_t> queue;
  queue.reserve(state.size() / 4 + 16);
  auto seed = [&](uint32_t i, uint32_t j, uint32_t k) {
    const uint64_t v = g.index(i, j, k);
    if (state[v] == kOpen) {
      state[v] = kExterior;
      queue.push_back(v);
    }
  };
  for (uint32_t k = 0; k < nz; ++k)
    for (uint32_t j = 0; j < ny; ++j) {
      if (k == 0 || k == nz - 1 || j == 0 || j == ny - 1) {
        for (uint32_t i = 0; i < nx; ++i) seed(i, j, k);
      } else {
        seed(0, j, k);
        seed(nx - 1, j, k);
      }
    }
  size_t head = 0;
  while (head < queue.size()) {
    const uint64_t v = queue[head++];
    const uint32_t i = uint32_t(v % nx), j = uint32_t((v / nx) % ny), k = uint32_t(v / sz);
    auto visit = [&](uint64_t w) {
      if (state[w] == kOpen) {
        state[w] = kExterior;
        queue.push_back(w);
      }
    };
    if (i > 0) visit(v - sx);
    if (i + 1 < nx) visit(v + sx);
    if (j > 0) visit(v - sy);
    if (j + 1 < ny) visit(v + sy);
    if (k > 0) visit(v - sz);
    if (k + 1 < nz) visit(v + sz);
  }
  return queue.size();
}

}  // namespace voxshell
