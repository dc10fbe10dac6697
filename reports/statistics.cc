#include "reports/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "common/summary_statistics.h"

namespace warmstart::reports {
namespace {

// The 2.5% and 97.5% percentiles (linear interpolation) of non-empty bootstrap statistics,
// sorted in place.
Interval CentralInterval95(std::vector<double>* statistics) {
  std::vector<double>& v = *statistics;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double position = q * (v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(position));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (position - lo) * (v[hi] - v[lo]);
  };
  return {at(0.025), at(0.975)};
}

}  // namespace

double Mean(const std::vector<double>& values) {
  return MeanOr(values, std::numeric_limits<double>::quiet_NaN());
}

double Median(const std::vector<double>& values) {
  return MedianOr(values, std::numeric_limits<double>::quiet_NaN());
}

Interval WilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0, 1};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Interval BootstrapMeanInterval(const std::vector<double>& values, int resamples, uint64_t seed) {
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  std::mt19937_64 rng(seed);
  std::vector<double> means(resamples);
  for (int r = 0; r < resamples; ++r) {
    double sum = 0;
    for (size_t i = 0; i < values.size(); ++i) sum += values[rng() % values.size()];
    means[r] = sum / values.size();
  }
  return CentralInterval95(&means);
}

double WilcoxonSignedRankP(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double x : differences) {
    if (x != 0 && std::isfinite(x)) d.push_back(x);
  }
  const int n = static_cast<int>(d.size());
  if (n == 0) return 1.0;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(d[a]) < std::abs(d[b]); });
  std::vector<double> rank(n);
  bool ties = false;
  double tie_term = 0;  // sum of t^3 - t over tie groups
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const double average = 0.5 * (i + j) + 1;
    for (int k = i; k <= j; ++k) rank[order[k]] = average;
    const int t = j - i + 1;
    if (t > 1) {
      ties = true;
      tie_term += static_cast<double>(t) * t * t - t;
    }
    i = j + 1;
  }
  double w_plus = 0;
  for (int i = 0; i < n; ++i) {
    if (d[i] > 0) w_plus += rank[i];
  }
  const double total = n * (n + 1) / 2.0;
  if (n <= 25 && !ties) {
    // Exact: number of subsets of {1..n} with each rank sum, by dynamic programming.
    const int max_sum = n * (n + 1) / 2;
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1;
    for (int r = 1; r <= n; ++r) {
      for (int s = max_sum; s >= r; --s) count[s] += count[s - r];
    }
    const double w = std::min(w_plus, total - w_plus);
    double tail = 0;
    for (int s = 0; s <= static_cast<int>(std::floor(w + 1e-9)); ++s) tail += count[s];
    return std::min(1.0, 2 * tail / std::pow(2.0, n));
  }
  const double mean = total / 2;
  const double variance = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0;
  if (variance <= 0) return 1.0;
  const double z = (std::abs(w_plus - mean) - 0.5) / std::sqrt(variance);
  return std::min(1.0, std::erfc(std::max(0.0, z) / std::sqrt(2.0)));
}

Interval PairedBootstrapRelativeChange(const std::vector<double>& a, const std::vector<double>& b,
                                       int resamples, uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.empty() || a.size() != b.size()) return {nan, nan};
  std::mt19937_64 rng(seed);
  std::vector<double> changes;
  changes.reserve(resamples);
  for (int r = 0; r < resamples; ++r) {
    double sum_a = 0, sum_b = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      const size_t k = rng() % a.size();
      sum_a += a[k];
      sum_b += b[k];
    }
    if (sum_b != 0) changes.push_back(sum_a / sum_b - 1);
  }
  if (changes.empty()) return {nan, nan};
  return CentralInterval95(&changes);
}

double McNemarExactP(int only_first, int only_second) {
  const int n = only_first + only_second;
  if (n == 0) return 1.0;
  const int k = std::min(only_first, only_second);
  // P(X <= k) for X ~ Binomial(n, 1/2), in logs to stay finite for large n.
  double tail = 0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  }
  return std::min(1.0, 2 * tail);
}

std::vector<double> HolmAdjust(const std::vector<double>& p_values) {
  std::vector<size_t> order;
  for (size_t i = 0; i < p_values.size(); ++i) {
    if (std::isfinite(p_values[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return p_values[x] < p_values[y]; });
  std::vector<double> adjusted(p_values.size(), std::numeric_limits<double>::quiet_NaN());
  const size_t m = order.size();
  double running = 0;
  for (size_t rank = 0; rank < m; ++rank) {
    const size_t i = order[rank];
    running = std::max(running, std::min(1.0, (m - rank) * p_values[i]));
    adjusted[i] = running;
  }
  return adjusted;
}

PairedChange ComparePaired(const std::vector<double>& a, const std::vector<double>& b) {
  PairedChange c;
  c.pairs = static_cast<int>(a.size());
  if (c.pairs == 0) return c;  // nothing paired: no change and no test (NaN), in every table
  if (Mean(b) != 0) c.relative_change = Mean(a) / Mean(b) - 1;
  c.bootstrap = PairedBootstrapRelativeChange(a, b);
  std::vector<double> differences;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) differences.push_back(a[i] - b[i]);
  c.wilcoxon_p = WilcoxonSignedRankP(differences);
  return c;
}

}  // namespace warmstart::reports
