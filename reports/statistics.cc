#include "reports/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "common/summary_statistics.h"

namespace warmstart::reports {
namespace {

// The central `level` percentiles (linear interpolation) of non-empty bootstrap statistics,
// sorted in place: the 2.5% and 97.5% ones for 0.95.
Interval CentralInterval(std::vector<double>* statistics, double level) {
  std::vector<double>& v = *statistics;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double position = q * (v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(position));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (position - lo) * (v[hi] - v[lo]);
  };
  const double tail = (1 - level) / 2;
  return {at(tail), at(1 - tail)};
}

Interval CentralInterval95(std::vector<double>* statistics) {
  return CentralInterval(statistics, 0.95);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each label's index in first-seen order; empty labels: every value its own cluster.
std::vector<int> ClusterIndex(const ClusterLabels& clusters, size_t n, int* count) {
  std::vector<int> index(n);
  if (clusters.empty()) {
    std::iota(index.begin(), index.end(), 0);
    *count = static_cast<int>(n);
    return index;
  }
  std::map<std::string, int> seen;
  for (size_t i = 0; i < n; ++i) {
    index[i] = seen.emplace(clusters.at(i), static_cast<int>(seen.size())).first->second;
  }
  *count = static_cast<int>(seen.size());
  return index;
}

// Per-cluster sums of a and of b (b empty: 1 per value, the cluster's size), clusters in
// first-seen order.
struct ClusterTotals {
  std::vector<double> a, b;
};
ClusterTotals SumByCluster(const std::vector<double>& a, const std::vector<double>& b,
                           const ClusterLabels& clusters) {
  int count = 0;
  const std::vector<int> index = ClusterIndex(clusters, a.size(), &count);
  ClusterTotals t{std::vector<double>(count, 0.0), std::vector<double>(count, 0.0)};
  for (size_t i = 0; i < a.size(); ++i) {
    t.a[index[i]] += a[i];
    t.b[index[i]] += b.empty() ? 1.0 : b[i];
  }
  return t;
}

// Percentile interval of sum(a) / sum(b) - `offset` over resamples of whole clusters (as many as
// there are, with replacement); resamples whose b sums to 0 are left out.
Interval ClusterRatioInterval(const ClusterTotals& t, double offset, double level, int resamples,
                              uint64_t seed) {
  const size_t count = t.a.size();
  std::mt19937_64 rng(seed);
  std::vector<double> ratios;
  ratios.reserve(resamples);
  for (int r = 0; r < resamples; ++r) {
    double sum_a = 0, sum_b = 0;
    for (size_t i = 0; i < count; ++i) {
      const size_t k = rng() % count;
      sum_a += t.a[k];
      sum_b += t.b[k];
    }
    if (sum_b != 0) ratios.push_back(sum_a / sum_b - offset);
  }
  if (ratios.empty()) return {kNaN, kNaN};
  return CentralInterval(&ratios, level);
}

// Linearised variance ratio of sum(a)/sum(b) (b empty: the mean): clustered over per pair.
double DesignEffectOf(const std::vector<double>& a, const std::vector<double>& b,
                      const ClusterLabels& clusters) {
  const size_t n = a.size();
  int count = 0;
  const std::vector<int> index = ClusterIndex(clusters, n, &count);
  if (count < 2 || n < 2) return kNaN;
  double sum_a = 0, sum_b = 0;
  for (size_t i = 0; i < n; ++i) {
    sum_a += a[i];
    sum_b += b.empty() ? 1.0 : b[i];
  }
  if (sum_b == 0) return kNaN;
  const double ratio = sum_a / sum_b;
  std::vector<double> cluster_residual(count, 0.0);
  double pair_squares = 0;
  for (size_t i = 0; i < n; ++i) {
    const double e = a[i] - ratio * (b.empty() ? 1.0 : b[i]);
    pair_squares += e * e;
    cluster_residual[index[i]] += e;
  }
  double cluster_squares = 0;
  for (double e : cluster_residual) cluster_squares += e * e;
  const double per_pair = n / (n - 1.0) * pair_squares;
  if (!(per_pair > 1e-300)) return kNaN;
  return count / (count - 1.0) * cluster_squares / per_pair;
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

int CountClusters(const ClusterLabels& clusters) {
  int count = 0;
  ClusterIndex(clusters, clusters.size(), &count);
  return count;
}

Interval ClusterBootstrapMeanInterval(const std::vector<double>& values,
                                      const ClusterLabels& clusters, double level, int resamples,
                                      uint64_t seed) {
  if (values.empty()) return {kNaN, kNaN};
  // The mean is the ratio of the values' sum to the count (SumByCluster's b: 1 per value).
  return ClusterRatioInterval(SumByCluster(values, {}, clusters), 0.0, level, resamples, seed);
}

Interval ClusterBootstrapRelativeChange(const std::vector<double>& a, const std::vector<double>& b,
                                        const ClusterLabels& clusters, double level,
                                        int resamples, uint64_t seed) {
  if (a.empty() || a.size() != b.size()) return {kNaN, kNaN};
  return ClusterRatioInterval(SumByCluster(a, b, clusters), 1.0, level, resamples, seed);
}

double SignFlipPermutationP(const std::vector<double>& a, const std::vector<double>& b,
                            const ClusterLabels& clusters, Alternative alternative, double ratio,
                            int draws, uint64_t seed) {
  if (a.empty() || a.size() != b.size()) return 1.0;
  const ClusterTotals t = SumByCluster(a, b, clusters);
  std::vector<double> d(t.a.size());
  double observed = 0;
  bool any = false;
  for (size_t c = 0; c < d.size(); ++c) {
    d[c] = t.a[c] - ratio * t.b[c];
    observed += d[c];
    any = any || d[c] != 0;
  }
  if (!any) return 1.0;
  double scale = 0;
  for (double x : d) scale = std::max(scale, std::abs(x));
  const double tolerance = 1e-9 * scale * d.size();  // sums equal up to rounding count as ties
  auto at_least_as_extreme = [&](double flipped) {
    switch (alternative) {
      case Alternative::kBelow: return flipped <= observed + tolerance;
      case Alternative::kAbove: return flipped >= observed - tolerance;
      default: return std::abs(flipped) >= std::abs(observed) - tolerance;
    }
  };
  const size_t count = d.size();
  if (count <= 16) {
    const uint32_t patterns = 1u << count;
    uint32_t extreme = 0;
    for (uint32_t mask = 0; mask < patterns; ++mask) {
      double sum = 0;
      for (size_t c = 0; c < count; ++c) sum += (mask >> c & 1u) ? -d[c] : d[c];
      extreme += at_least_as_extreme(sum) ? 1 : 0;
    }
    return static_cast<double>(extreme) / patterns;
  }
  std::mt19937_64 rng(seed);
  int extreme = 0;
  for (int r = 0; r < draws; ++r) {
    double sum = 0;
    for (size_t c = 0; c < count; ++c) sum += (rng() & 1u) ? -d[c] : d[c];
    extreme += at_least_as_extreme(sum) ? 1 : 0;
  }
  return (1.0 + extreme) / (1.0 + draws);
}

double RatioDesignEffect(const std::vector<double>& a, const std::vector<double>& b,
                         const ClusterLabels& clusters) {
  if (a.size() != b.size()) return kNaN;
  return DesignEffectOf(a, b, clusters);
}

double MeanDesignEffect(const std::vector<double>& values, const ClusterLabels& clusters) {
  return DesignEffectOf(values, {}, clusters);
}

EquivalenceTest RatioEquivalenceTest(const std::vector<double>& a, const std::vector<double>& b,
                                     const ClusterLabels& clusters, double lower_margin,
                                     double upper_margin) {
  EquivalenceTest test;
  test.lower_margin = lower_margin;
  test.upper_margin = upper_margin;
  if (a.empty() || a.size() != b.size()) return test;
  test.p_lower = std::isfinite(lower_margin)
                     ? SignFlipPermutationP(a, b, clusters, Alternative::kAbove, 1 + lower_margin)
                     : 0.0;
  test.p_upper = std::isfinite(upper_margin)
                     ? SignFlipPermutationP(a, b, clusters, Alternative::kBelow, 1 + upper_margin)
                     : 0.0;
  test.p = std::max(test.p_lower, test.p_upper);
  return test;
}

Interval NewcombePairedDifference(double both, double only_first, double only_second,
                                  double neither, double z) {
  const double n = both + only_first + only_second + neither;
  if (!(n > 0)) return {kNaN, kNaN};
  // Wilson's interval with fractional counts.
  auto wilson = [&](double successes) {
    const double p = successes / n, z2 = z * z;
    const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
    const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
    return Interval{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  };
  const double p1 = (both + only_first) / n, p2 = (both + only_second) / n;
  const Interval w1 = wilson(both + only_first), w2 = wilson(both + only_second);
  // With no discordant pair the correlation estimate is 1 whenever both other cells are
  // filled, and the interval would shrink to the Wilson intervals' asymmetry (about +-4 points
  // from 4 + 6 pairs); so phi is 0 then, as when a margin is empty.
  const double denominator = (both + only_first) * (only_second + neither) *
                             (both + only_second) * (only_first + neither);
  const bool discordant = only_first + only_second > 0;
  const double phi = denominator > 0 && discordant
                         ? (both * neither - only_first * only_second) / std::sqrt(denominator)
                         : 0;
  const double lower_1 = p1 - w1.low, upper_1 = w1.high - p1;
  const double lower_2 = p2 - w2.low, upper_2 = w2.high - p2;
  const double delta =
      std::sqrt(std::max(0.0, lower_1 * lower_1 - 2 * phi * lower_1 * upper_2 + upper_2 * upper_2));
  const double epsilon =
      std::sqrt(std::max(0.0, upper_1 * upper_1 - 2 * phi * upper_1 * lower_2 + lower_2 * lower_2));
  const double difference = p1 - p2;
  return {std::max(-1.0, difference - delta), std::min(1.0, difference + epsilon)};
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

PairedChange ComparePaired(const std::vector<double>& a, const std::vector<double>& b,
                           const ClusterLabels& clusters, double upper_margin) {
  PairedChange c;
  c.pairs = static_cast<int>(a.size());
  if (c.pairs == 0) return c;  // nothing paired: no change and no test (NaN), in every table
  c.clusters = clusters.empty() ? c.pairs : CountClusters(clusters);
  if (Mean(b) != 0) c.relative_change = Mean(a) / Mean(b) - 1;
  c.bootstrap = ClusterBootstrapRelativeChange(a, b, clusters);
  c.permutation_p = SignFlipPermutationP(a, b, clusters);
  std::vector<double> differences;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) differences.push_back(a[i] - b[i]);
  c.wilcoxon_p = WilcoxonSignedRankP(differences);
  c.design_effect = RatioDesignEffect(a, b, clusters);
  if (std::isfinite(upper_margin)) {
    c.margin_test = RatioEquivalenceTest(a, b, clusters,
                                         -std::numeric_limits<double>::infinity(), upper_margin);
  }
  return c;
}

}  // namespace warmstart::reports
