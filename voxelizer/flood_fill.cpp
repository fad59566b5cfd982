#include "voxelizer/flood_fill.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstring>

#include "voxelizer/voxel_state.h"

namespace voxshell {

// Two steps.
// 1. Rows (along x) are filled from both of their ends up to their first and last surface voxel, in parallel:
// the
//    ends of a row lie on the grid border, so those stretches are reached from it without leaving the row,
//    and a row without surface voxels is exterior whole. On a typical grid this settles most exterior voxels
//    at memset speed.
// 2. What is left open lies between surface voxels of its row. Every such run that lies on the border or
// touches a
//    step-1 voxel in a neighbouring row (j +- 1, k +- 1) seeds a span fill: each seed grows into its whole
//    run of open voxels and the runs beside it in the neighbouring rows are pushed in turn. Same result as a
//    6-connected breadth-first search from the border, with sequential memory access.
uint64_t flood_fill_exterior(const GridSpec& g, VoxelStates& state, std::vector<RowSpan>* solid) {
  const int nx = int(g.nx), ny = int(g.ny), nz = int(g.nz);
  const size_t rows = size_t(ny) * size_t(nz);
  auto row = [&](int j, int k) { return state.data() + g.index(0, uint32_t(j), uint32_t(k)); };
  // Step 1, remembering each row's inner stretch [first, last] (first > last: none).
  std::vector<int> first(rows), last(rows);
  std::atomic<uint64_t> filled{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& br) {
    uint64_t local = 0;
    for (size_t r = br.begin(); r != br.end(); ++r) {
      uint8_t* s = state.data() + r * size_t(nx);
      // memchr and memrchr scan whole vectors at a time.
      const void* fa = std::memchr(s, kSurface, size_t(nx));
      const int a = fa ? int(static_cast<const uint8_t*>(fa) - s) : nx;
      const void* fb = a < nx ? memrchr(s + a, kSurface, size_t(nx - a)) : nullptr;
      const int b = fb ? int(static_cast<const uint8_t*>(fb) - s) : a - 1;
      std::memset(s, kExterior, size_t(a));
      if (b + 1 < nx && a < nx) std::memset(s + b + 1, kExterior, size_t(nx - 1 - b));
      local += uint64_t(a == nx ? nx : a + (nx - 1 - b));
      first[r] = a, last[r] = a == nx ? -1 : b;
    }
    filled.fetch_add(local, std::memory_order_relaxed);
  });

  // Step 2: seeds, found in parallel.
  struct Seed {
    int i, j, k;
  };
  tbb::enumerable_thread_specific<std::vector<Seed>> seeds;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rows, 64), [&](const tbb::blocked_range<size_t>& br) {
    std::vector<Seed>& out = seeds.local();
    for (size_t r = br.begin(); r != br.end(); ++r) {
      const int j = int(r % size_t(ny)), k = int(r / size_t(ny));
      const uint8_t* s = state.data() + r * size_t(nx);
      const int nb[4][2] = {{j - 1, k}, {j + 1, k}, {j, k - 1}, {j, k + 1}};
      for (int i = first[r] + 1; i < last[r]; ++i) {
        if (s[i] != kOpen || s[i - 1] == kOpen) continue;  // the start of an open run
        int e = i;
        while (s[e + 1] == kOpen) ++e;
        // A run in a row on the grid border is on the border itself.
        bool touches = j == 0 || k == 0 || j == ny - 1 || k == nz - 1;
        for (const auto& n : nb) {
          if (touches) break;
          if (n[0] < 0 || n[0] >= ny || n[1] < 0 || n[1] >= nz) continue;
          touches = std::memchr(row(n[0], n[1]) + i, kExterior, size_t(e - i + 1)) != nullptr;
        }
        if (touches) out.push_back({i, j, k});
        i = e;
      }
    }
  });
  std::vector<Seed> stack;
  for (auto& s : seeds) stack.insert(stack.end(), s.begin(), s.end());
  uint64_t more = 0;
  while (!stack.empty()) {
    const Seed s = stack.back();
    stack.pop_back();
    uint8_t* r = row(s.j, s.k);
    if (r[s.i] != kOpen) continue;
    int a = s.i, b = s.i;
    while (a > 0 && r[a - 1] == kOpen) --a;
    while (b + 1 < nx && r[b + 1] == kOpen) ++b;
    std::memset(r + a, kExterior, size_t(b - a + 1));
    more += uint64_t(b - a + 1);
    const int nb[4][2] = {{s.j - 1, s.k}, {s.j + 1, s.k}, {s.j, s.k - 1}, {s.j, s.k + 1}};
    for (const auto& n : nb) {
      if (n[0] < 0 || n[0] >= ny || n[1] < 0 || n[1] >= nz) continue;
      const uint8_t* q = row(n[0], n[1]);
      for (int i = a; i <= b; ++i)
        if (q[i] == kOpen && (i == a || q[i - 1] != kOpen)) stack.push_back({i, n[0], n[1]});
    }
  }
  if (solid) {
    // Step 2 turns open voxels between a row's first and last surface voxels exterior, never those two.
    solid->resize(rows);
    for (size_t r = 0; r < rows; ++r)
      (*solid)[r] = first[r] <= last[r] ? RowSpan{first[r], last[r] + 1} : RowSpan{nx, 0};
  }
  return filled.load() + more;
}

}  // namespace voxshell
