#include "voxelizer/edge_runs.h"

#include <algorithm>

namespace voxshell {

EdgeRuns edge_runs(size_t nv, const std::vector<std::array<uint32_t, 3>>& tris) {
  const size_t nh = 3 * tris.size();
  auto ends = [&](size_t h) {
    const auto& t = tris[h / 3];
    const uint32_t a = t[h % 3], b = t[(h % 3 + 1) % 3];
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  std::vector<uint32_t> start(nv + 1, 0);
  for (size_t h = 0; h < nh; ++h) {
    const auto [lo, hi] = ends(h);
    if (lo != hi) ++start[lo + 1];
  }
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  EdgeRuns out;
  out.half.resize(start[nv]);
  std::vector<uint32_t> other(start[nv]);  // each entry's higher vertex: the sort key, read once
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t h = 0; h < nh; ++h) {
    const auto [lo, hi] = ends(h);
    if (lo == hi) continue;
    other[fill[lo]] = hi;
    out.half[fill[lo]++] = uint32_t(h);
  }
  out.run.reserve(out.half.size() / 2 + 1);
  for (size_t lo = 0; lo < nv; ++lo) {
    uint32_t* g = out.half.data() + start[lo];
    uint32_t* key = other.data() + start[lo];
    const uint32_t n = start[lo + 1] - start[lo];
    for (uint32_t i = 1; i < n; ++i)  // insertion sort (stable): a vertex has a handful of edges
      for (uint32_t j = i; j > 0 && key[j - 1] > key[j]; --j)
        std::swap(g[j - 1], g[j]), std::swap(key[j - 1], key[j]);
    for (uint32_t i = 0; i < n;) {
      out.run.push_back(start[lo] + i);
      uint32_t j = i + 1;
      while (j < n && key[j] == key[i]) ++j;
      i = j;
    }
  }
  out.run.push_back(uint32_t(out.half.size()));
  return out;
}

}  // namespace voxshell
