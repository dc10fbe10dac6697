#pragma once

// The statistics of the report tables: means and medians, Wilson, bootstrap and Newcombe
// intervals, cluster-aware paired comparisons (bootstrap, sign-flip permutation, Wilcoxon,
// design effect), McNemar's exact test and Holm's adjustment.

#include <cstdint>
#include <limits>
#include <string>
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

// ---- Clustered data --------------------------------------------------------------------------
// Values or pairs drawn in clusters: equal labels were drawn together (the flights of one world
// seed, the replanning problems of one source flight), and the clusters, not the values, are the
// independent units. With every label distinct each value is its own cluster.
using ClusterLabels = std::vector<std::string>;

// Distinct labels.
int CountClusters(const ClusterLabels& clusters);

// Percentile bootstrap interval of the mean resampling whole clusters (each resample draws as many
// clusters as there are, with replacement, in first-seen order: with distinct labels exactly
// BootstrapMeanInterval's draws); `level` e.g. 0.95. NaN bounds when empty.
Interval ClusterBootstrapMeanInterval(const std::vector<double>& values,
                                      const ClusterLabels& clusters, double level = 0.95,
                                      int resamples = 2000, uint64_t seed = 1);

// Percentile cluster bootstrap interval of the relative change of paired means,
// mean(a) / mean(b) - 1, each cluster's pairs resampled together (distinct labels: exactly
// PairedBootstrapRelativeChange's draws). NaN bounds when there are no pairs.
Interval ClusterBootstrapRelativeChange(const std::vector<double>& a, const std::vector<double>& b,
                                        const ClusterLabels& clusters, double level = 0.95,
                                        int resamples = 2000, uint64_t seed = 1);

// Paired sign-flip permutation test of the ratio of means, on the clusters: under the null, a
// and `ratio` x b are exchangeable within each cluster, so each cluster's totals (its pairs'
// sums, the cluster mean times its size) of a and ratio x b may swap. The statistic is the
// reported one, mean(a) / (ratio x mean(b)): since sum(a) + ratio x sum(b) is the same under
// every swap, it is monotone in D = sum(a) - ratio x sum(b) (for positive totals, as times,
// iterations and costs are). The two-sided test is symmetric in log(mean(a) / mean(b)).
//   two-sided:        p = P(|D*| >= |D|)           (H0: the ratio is 1)
//   below `ratio`:    p = P(D* <= D)               (H0: mean(a)/mean(b) >= ratio)
//   above `ratio`:    p = P(D* >= D)               (H0: mean(a)/mean(b) <= ratio)
// Exact over all 2^C sign patterns for C <= 16 clusters, else `draws` random patterns with the
// observed one counted in (p = (1 + k) / (1 + draws)), deterministic for a seed. 1 without pairs
// or when every cluster's difference is 0.
enum class Alternative { kTwoSided, kBelow, kAbove };
double SignFlipPermutationP(const std::vector<double>& a, const std::vector<double>& b,
                            const ClusterLabels& clusters,
                            Alternative alternative = Alternative::kTwoSided, double ratio = 1.0,
                            int draws = 20000, uint64_t seed = 1);

// Design effect of the ratio of means mean(a) / mean(b): the linearised (Taylor) variance of
// the ratio with the clusters as the units over the same with every pair its own unit,
//   [C / (C - 1) sum_c E_c^2] / [n / (n - 1) sum_i e_i^2],  e_i = a_i - R b_i, E_c = sum_{i in c} e_i.
// 1 means clustering costs nothing; 2 halves the effective number of pairs. NaN with fewer
// than 2 clusters or when every e_i is 0.
double RatioDesignEffect(const std::vector<double>& a, const std::vector<double>& b,
                         const ClusterLabels& clusters);
// The same for a mean (a_i - mean, b = 1).
double MeanDesignEffect(const std::vector<double>& values, const ClusterLabels& clusters);

// Two one-sided tests (TOST) that the change mean(a) / mean(b) - 1 lies inside
// (lower_margin, upper_margin); a margin of -inf / +inf leaves that side untested (a
// non-inferiority test). Each side is a one-sided SignFlipPermutationP; p = the larger.
struct EquivalenceTest {
  double lower_margin = -std::numeric_limits<double>::infinity();
  double upper_margin = std::numeric_limits<double>::infinity();
  double p_lower = std::numeric_limits<double>::quiet_NaN();  // H0: change <= lower_margin
  double p_upper = std::numeric_limits<double>::quiet_NaN();  // H0: change >= upper_margin
  double p = std::numeric_limits<double>::quiet_NaN();
  bool Shown(double alpha = 0.05) const { return p < alpha; }
};
EquivalenceTest RatioEquivalenceTest(const std::vector<double>& a, const std::vector<double>& b,
                                     const ClusterLabels& clusters, double lower_margin,
                                     double upper_margin);

// Newcombe's hybrid score interval (his method 10, 1998) of the difference of two paired
// proportions, p1 - p2, from the 2x2 counts: both succeeded, only the first, only the second,
// neither. Counts may be fractional (an effective sample: counts / design effect). `z` 1.645
// gives the 90% interval whose inclusion in (-m, +m) is TOST at 5%. The correlation phi is taken
// as 0 when a margin is empty or no pair is discordant (method 10's phi of 1 there would shrink
// the interval to nothing). NaN without pairs.
Interval NewcombePairedDifference(double both, double only_first, double only_second,
                                  double neither, double z = 1.96);

// A paired comparison of a[i] with b[i], drawn in `clusters` (empty: every pair its own): the
// relative change of the means, mean(a) / mean(b) - 1 (NaN when mean(b) is 0), its cluster
// bootstrap 95% interval, the sign-flip permutation p of the clusters (the primary test), the
// Wilcoxon signed-rank p of the differences a[i] - b[i] (a robustness check that ignores the
// clusters; 1 when every difference is 0), the number of clusters and the design effect. With a
// finite `upper_margin` also the non-inferiority test that the change is below it. Without pairs
// every field but `pairs` is NaN: there is nothing to compare and no test to count in a Holm
// family.
struct PairedChange {
  int pairs = 0;
  int clusters = 0;
  double relative_change = std::numeric_limits<double>::quiet_NaN();
  Interval bootstrap{std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::quiet_NaN()};
  double permutation_p = std::numeric_limits<double>::quiet_NaN();
  double wilcoxon_p = std::numeric_limits<double>::quiet_NaN();
  double design_effect = std::numeric_limits<double>::quiet_NaN();
  EquivalenceTest margin_test;  // p NaN unless an upper margin was asked for
};
PairedChange ComparePaired(const std::vector<double>& a, const std::vector<double>& b,
                           const ClusterLabels& clusters = {},
                           double upper_margin = std::numeric_limits<double>::quiet_NaN());

// Two-sided exact McNemar test of paired binary outcomes: `only_first` pairs where only the
// first succeeded, `only_second` where only the second did (the discordant pairs). The p-value
// of the binomial(b + c, 1/2) test, capped at 1; 1 when there is no discordant pair.
double McNemarExactP(int only_first, int only_second);

// Holm-Bonferroni adjusted p-values of one family of tests, in the input order (monotone,
// capped at 1). NaN entries are not tests: they stay NaN and do not count in the family size.
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

}  // namespace warmstart::reports
