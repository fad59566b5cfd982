// Order statistics of samples: the median and quantiles the benchmarks and the real-time statistics report.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace voxshell {

// The q-quantile (0 <= q <= 1) of v: the sorted samples' element at index floor(q n) (the last for q = 1), so
// that the 0.5-quantile is the median below and every figure in the benchmarks uses one rule. 0 for no
// samples. v is reordered.
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(k), v.end());
  return v[k];
}

// The median: the sorted samples' element at index n / 2 (the upper median for an even count).
inline double median(std::vector<double> v) {
  return quantile(v, 0.5);
}

}  // namespace voxshell
