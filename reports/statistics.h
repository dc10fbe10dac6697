#pragma once

#include <cstdint>
#include <limits>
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

// Percentile bootstrap interval (95%) of the relative change of paired means,
// mean(a) / mean(b) - 1, resampling the pairs (a[i], b[i]) together; deterministic for a seed.
// NaN bounds when there are no pairs.
Interval PairedBootstrapRelativeChange(const std::vector<double>& a, const std::vector<double>& b,
                                       int resamples = 2000, uint64_t seed = 1);

// A paired comparison of a[i] with b[i]: the relative change of the means, mean(a) / mean(b) - 1
// (NaN when mean(b) is 0), its paired bootstrap 95% interval, and the Wilcoxon signed-rank p of
// the differences a[i] - b[i] (1 when every difference is 0). Without pairs every field but
// `pairs` is NaN: there is nothing to compare and no test to count in a Holm family.
struct PairedChange {
  int pairs = 0;
  double relative_change = std::numeric_limits<double>::quiet_NaN();
  Interval bootstrap{std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::quiet_NaN()};
  double wilcoxon_p = std::numeric_limits<double>::quiet_NaN();
};
PairedChange ComparePaired(const std::vector<double>& a, const std::vector<double>& b);

// Two-sided exact McNemar test of paired binary outcomes: `only_first` pairs where only the
// first succeeded, `only_second` where only the second did (the discordant pairs). The p-value
// of the binomial(b + c, 1/2) test, capped at 1; 1 when there is no discordant pair.
double McNemarExactP(int only_first, int only_second);

// Holm-Bonferroni adjusted p-values of one family of tests, in the input order (monotone,
// capped at 1). NaN entries are not tests: they stay NaN and do not count in the family size.
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

}  // namespace warmstart::reports
