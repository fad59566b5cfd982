#include "voxelizer/flood_fill.h"

#include "voxelizer/voxel_state.h"

namespace voxshell {

// Span (scanline) fill: each seed grows into the whole run of open voxels along x that holds it, and the rows
// beside the run (j +- 1, k +- 1) are scanned for runs to seed. Same result as a 6-connected breadth-first
// search, with sequential memory access and no index arithmetic per voxel.
uint64_t flood_fill_exterior(const GridSpec& g, std::vector<uint8_t>& state) {
  const int nx = int(g.nx), ny = int(g.ny), nz = int(g.nz);
  struct Seed {
    int i, j, k;
  };
  std::vector<Seed> stack;
  uint64_t filled = 0;
  auto row = [&](int j, int k) { return state.data() + g.index(0, uint32_t(j), uint32_t(k)); };
  auto fill_from = [&](int i0, int j0, int k0) {
    stack.push_back({i0, j0, k0});
    while (!stack.empty()) {
      const Seed s = stack.back();
      stack.pop_back();
      uint8_t* r = row(s.j, s.k);
      if (r[s.i] != kOpen) continue;
      int a = s.i, b = s.i;
      while (a > 0 && r[a - 1] == kOpen) --a;
      while (b + 1 < nx && r[b + 1] == kOpen) ++b;
      for (int i = a; i <= b; ++i) r[i] = kExterior;
      filled += uint64_t(b - a + 1);
      const int nb[4][2] = {{s.j - 1, s.k}, {s.j + 1, s.k}, {s.j, s.k - 1}, {s.j, s.k + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[0] >= ny || n[1] < 0 || n[1] >= nz) continue;
        const uint8_t* q = row(n[0], n[1]);
        for (int i = a; i <= b; ++i)
          if (q[i] == kOpen && (i == a || q[i - 1] != kOpen)) stack.push_back({i, n[0], n[1]});
      }
    }
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      if (k == 0 || k == nz - 1 || j == 0 || j == ny - 1) {
        for (int i = 0; i < nx; ++i)
          if (row(j, k)[i] == kOpen) fill_from(i, j, k);
      } else {
        if (row(j, k)[0] == kOpen) fill_from(0, j, k);
        if (row(j, k)[nx - 1] == kOpen) fill_from(nx - 1, j, k);
      }
    }
  return filled;
}

}  // namespace voxshell
