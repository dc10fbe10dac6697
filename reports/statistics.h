#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace warmstart::reports {

double Mean(const std::vector<double>& values);    // NaN when empty
double Median(const std::vector<double>& values);  // NaN when empty

struct Interval {
  double low = 0, high = 0;
};

// Wilson score interval of a binomial proportion (z = 1.96: 95%).
Interval WilsonInterval(int successes, int trials, double z = 1.96);

// Percentile bootstrap interval of the mean (95%), deterministic for a seed.
Interval BootstrapMeanInterval(const std::vector<double>& values, int resamples = 2000,
                               uint64_t seed = 1);

// Two-sided p-value of the Wilcoxon signed-rank test of paired differences against zero. Zero
// differences are dropped (Wilcoxon's convention); tied magnitudes get average ranks. Exact
// distribution for n <= 25 without ties, else the normal approximation with tie correction and
// continuity correction. Returns 1 when no non-zero difference remains.
double WilcoxonSignedRankP(const std::vector<double>& differences);

}  // namespace warmstart::reports
