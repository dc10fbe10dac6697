#pragma once

// Mean and median of samples, with the value for no samples given by the caller (records write
// 0 for "nothing measured", reports NaN for "no data").

#include <algorithm>
#include <numeric>
#include <vector>

namespace warmstart {

inline double MeanOr(const std::vector<double>& values, double if_empty) {
  if (values.empty()) return if_empty;
  return std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

inline double MedianOr(std::vector<double> values, double if_empty) {
  if (values.empty()) return if_empty;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace warmstart
