// Order statistics of samples: the median and quantiles the benchmarks and the real-time statistics report.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace voxshell {

// The q-quantile (0 <= q <= 1) of v by the nearest rank (the sample at rank ceil(q n), 1-based); 0 for no
// samples. v is reordered.
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t n = v.size();
  size_t rank = size_t(std::ceil(q * double(n)));
  rank = rank < 1 ? 0 : std::min(rank, n) - 1;
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(rank), v.end());
  return v[rank];
}

// The median: the sample at index n / 2 of the sorted samples (the upper median for an even count).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace voxshell
