#include "reports/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace warmstart::reports {
namespace {

TEST(StatisticsTest, MeanAndMedian) {
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6}), 3);
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(Mean({})));
}

TEST(StatisticsTest, WilsonIntervalMatchesHandComputation) {
  // p = 0.8, n = 10, z = 1.96: centre 0.99208 / 1.38416, half 0.313624 / 1.38416.
  const Interval i = WilsonInterval(8, 10);
  EXPECT_NEAR(i.low, 0.490156, 1e-5);
  EXPECT_NEAR(i.high, 0.943318, 1e-5);
  const Interval all = WilsonInterval(20, 20);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
  EXPECT_NEAR(all.low, 20.0 / (20 + 3.8416), 1e-4);
}

TEST(StatisticsTest, WilcoxonExactSmallSamples) {
  EXPECT_NEAR(WilcoxonSignedRankP({1, 2, 3, 4, 5}), 2.0 / 32, 1e-12);
  // Ranks 1..6, W- = 1 + 4 = 5; 10 of the 64 sign patterns have a rank sum <= 5.
  EXPECT_NEAR(WilcoxonSignedRankP({-1, 2, 3, -4, 5, 6}), 20.0 / 64, 1e-12);
  EXPECT_NEAR(WilcoxonSignedRankP({0, 0, 1, 2, 3, 4, 5}), 2.0 / 32, 1e-12);  // zeros dropped
  EXPECT_EQ(WilcoxonSignedRankP({0, 0}), 1.0);
}

TEST(StatisticsTest, WilcoxonNormalApproximationWithTies) {
  // 30 equal positive differences: W+ = 465, mean 232.5, variance 2363.75 - 26970/48.
  std::vector<double> d(30, 1.0);
  const double z = (465 - 232.5 - 0.5) / std::sqrt(2363.75 - 26970.0 / 48);
  EXPECT_NEAR(WilcoxonSignedRankP(d), std::erfc(z / std::sqrt(2.0)), 1e-12);
  // Symmetric differences: no evidence at all.
  EXPECT_GT(WilcoxonSignedRankP({-3, -2, -1, 1, 2, 3, -1, 1, -2, 2, 3, -3, 4, -4, 5, -5, 6, -6,
                                 7, -7, 8, -8, 9, -9, 10, -10, 11, -11}),
            0.9);
}

TEST(StatisticsTest, BootstrapIntervalIsDeterministicAndCoversTheMean) {
  const std::vector<double> v = {3, 5, 4, 6, 5, 4, 7, 5, 4, 6};
  const Interval a = BootstrapMeanInterval(v, 2000, 7), b = BootstrapMeanInterval(v, 2000, 7);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LT(a.low, Mean(v));
  EXPECT_GT(a.high, Mean(v));
  EXPECT_GT(a.low, 4.0);
  EXPECT_LT(a.high, 5.9);
}

TEST(StatisticsTest, McNemarExactMatchesTheBinomialTest) {
  // 1 vs 9 discordant pairs: 2 * P(X <= 1), X ~ Bin(10, 1/2) = 2 * 11 / 1024.
  EXPECT_NEAR(McNemarExactP(1, 9), 22.0 / 1024.0, 1e-12);
  EXPECT_NEAR(McNemarExactP(9, 1), 22.0 / 1024.0, 1e-12);
  EXPECT_DOUBLE_EQ(McNemarExactP(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(McNemarExactP(5, 5), 1.0);  // capped
  EXPECT_NEAR(McNemarExactP(0, 3), 0.25, 1e-12);
  // Large n stays finite: 2 * P(X <= 100), X ~ Bin(300, 1/2), is tiny but positive.
  const double p = McNemarExactP(100, 200);
  EXPECT_GT(p, 0);
  EXPECT_LT(p, 1e-7);
}

TEST(StatisticsTest, HolmAdjustsInInputOrderAndSkipsNaN) {
  const std::vector<double> adjusted = HolmAdjust({0.01, 0.04, 0.03, NAN});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-12);  // 3 x 0.01
  EXPECT_NEAR(adjusted[1], 0.06, 1e-12);  // max(2 x 0.03, 1 x 0.04): monotone
  EXPECT_NEAR(adjusted[2], 0.06, 1e-12);
  EXPECT_TRUE(std::isnan(adjusted[3]));
  EXPECT_DOUBLE_EQ(HolmAdjust({0.6, 0.7})[0], 1.0);  // capped
}

// Nothing paired is no comparison and no test: NaN throughout (one result for every table), so
// a Holm family leaves it out instead of counting a p of 1.
TEST(StatisticsTest, ComparingNothingPairedGivesNoTest) {
  const PairedChange none = ComparePaired({}, {});
  EXPECT_EQ(none.pairs, 0);
  EXPECT_TRUE(std::isnan(none.relative_change));
  EXPECT_TRUE(std::isnan(none.bootstrap.low));
  EXPECT_TRUE(std::isnan(none.bootstrap.high));
  EXPECT_TRUE(std::isnan(none.wilcoxon_p));
  const std::vector<double> adjusted = HolmAdjust({0.02, none.wilcoxon_p});
  EXPECT_NEAR(adjusted[0], 0.02, 1e-12);  // a family of one
  const PairedChange same = ComparePaired({1, 2}, {1, 2});  // pairs, every difference 0
  EXPECT_DOUBLE_EQ(same.wilcoxon_p, 1.0);
  EXPECT_DOUBLE_EQ(same.relative_change, 0.0);
}

TEST(StatisticsTest, PairedBootstrapOfRelativeChange) {
  std::vector<double> a, b;
  for (int i = 1; i <= 40; ++i) {
    b.push_back(i);
    a.push_back(0.8 * i);
  }
  const Interval exact = PairedBootstrapRelativeChange(a, b);
  EXPECT_NEAR(exact.low, -0.2, 1e-12);  // every resample has the same ratio
  EXPECT_NEAR(exact.high, -0.2, 1e-12);
  a[3] += 5;
  a[17] -= 3;
  const Interval noisy = PairedBootstrapRelativeChange(a, b, 2000, 3);
  const double point = Mean(a) / Mean(b) - 1;
  EXPECT_LT(noisy.low, point);
  EXPECT_GT(noisy.high, point);
  EXPECT_EQ(noisy.low, PairedBootstrapRelativeChange(a, b, 2000, 3).low);
  EXPECT_TRUE(std::isnan(PairedBootstrapRelativeChange({}, {}).low));
}

// Two clusters, totals x = (a 2, b 2) over two pairs and y = (a 3, b 1) over one: a cluster
// resample is xx (change 4/4 - 1 = 0), xy or yx (5/3 - 1 = 2/3) or yy (6/2 - 1 = 2) with
// probabilities 1/4, 1/2, 1/4, so the central 95% is [0, 2] and the central 40% (the 30% and 70%
// percentiles, well inside the middle half) is [2/3, 2/3].
// Resampling the three pairs instead would also draw ratios like 1/1 - 1 with a and b = 1.
TEST(StatisticsTest, ClusterBootstrapResamplesWholeClusters) {
  const std::vector<double> a = {1, 1, 3}, b = {1, 1, 1};
  const ClusterLabels clusters = {"x", "x", "y"};
  const Interval i95 = ClusterBootstrapRelativeChange(a, b, clusters, 0.95);
  EXPECT_NEAR(i95.low, 0.0, 1e-12);
  EXPECT_NEAR(i95.high, 2.0, 1e-12);
  const Interval i40 = ClusterBootstrapRelativeChange(a, b, clusters, 0.40);
  EXPECT_NEAR(i40.low, 2.0 / 3, 1e-12);
  EXPECT_NEAR(i40.high, 2.0 / 3, 1e-12);
  // The mean of {1, 1 | 3}: xx 1, xy 5/3, yy 3.
  const Interval mean95 = ClusterBootstrapMeanInterval(a, clusters, 0.95);
  EXPECT_NEAR(mean95.low, 1.0, 1e-12);
  EXPECT_NEAR(mean95.high, 3.0, 1e-12);
  // Distinct labels draw exactly what the unclustered bootstraps draw.
  std::vector<double> x, y;
  ClusterLabels own;
  for (int i = 0; i < 30; ++i) {
    x.push_back(1 + (i * 7) % 11);
    y.push_back(2 + (i * 5) % 13);
    own.push_back(std::to_string(i));
  }
  const Interval plain = PairedBootstrapRelativeChange(x, y);
  const Interval per_cluster = ClusterBootstrapRelativeChange(x, y, own);
  EXPECT_DOUBLE_EQ(plain.low, per_cluster.low);
  EXPECT_DOUBLE_EQ(plain.high, per_cluster.high);
  EXPECT_DOUBLE_EQ(BootstrapMeanInterval(x).low, ClusterBootstrapMeanInterval(x, own).low);
  EXPECT_EQ(CountClusters(clusters), 2);
  EXPECT_EQ(CountClusters(own), 30);
}

// Cluster differences 3, 1, 2 (cluster c's a total minus its b total): the 8 sign patterns sum
// to 6, 4, 2, 0, 0, -2, -4, -6; |sum| >= 6 in 2 of them (p = 1/4), sum >= 6 in 1 (p = 1/8).
TEST(StatisticsTest, SignFlipPermutationTestOfClusterTotals) {
  const std::vector<double> a = {2, 2, 1, 5}, b = {1, 0, 0, 3};
  const ClusterLabels clusters = {"p", "p", "q", "r"};  // p: 4 - 1 = 3, q: 1, r: 2
  EXPECT_DOUBLE_EQ(SignFlipPermutationP(a, b, clusters), 0.25);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP(a, b, clusters, Alternative::kAbove), 0.125);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP(a, b, clusters, Alternative::kBelow), 1.0);
  // Against a ratio: a = {2, 4}, b = {1, 2}; at ratio 2 every difference is 0 (p = 1); at 1.5
  // the differences are 0.5 and 1: the sums 1.5, 0.5, -0.5, -1.5, and >= 1.5 in 1 of 4.
  EXPECT_DOUBLE_EQ(SignFlipPermutationP({2, 4}, {1, 2}, {}, Alternative::kTwoSided, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP({2, 4}, {1, 2}, {}, Alternative::kAbove, 1.5), 0.25);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP({2, 4}, {1, 2}, {}, Alternative::kBelow, 1.5), 1.0);
  // The same 40 pairs, all a = b + 1, in 2 clusters of 20 or 40 of 1: clustering leaves 2 units,
  // whose 4 patterns give p = 1/2; 40 units by random patterns (2^-39 exactly) give about 1 /
  // (1 + draws).
  std::vector<double> x, y;
  ClusterLabels two, forty;
  for (int i = 0; i < 40; ++i) {
    y.push_back(i);
    x.push_back(i + 1);
    two.push_back(i < 20 ? "first" : "second");
    forty.push_back(std::to_string(i));
  }
  EXPECT_DOUBLE_EQ(SignFlipPermutationP(x, y, two), 0.5);
  const double many = SignFlipPermutationP(x, y, forty, Alternative::kTwoSided, 1.0, 20000, 7);
  EXPECT_GE(many, 1.0 / 20001);
  EXPECT_LT(many, 3.0 / 20001);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP({1, 2}, {1, 2}, {}), 1.0);
  EXPECT_DOUBLE_EQ(SignFlipPermutationP({}, {}, {}), 1.0);
}

// a = {1, 1 | 3, 3}, b = 1: R = 2, residuals -1, -1, 1, 1: per pair 4/3 x 4 = 16/3; cluster sums
// -2, 2: 2/1 x 8 = 16; design effect 3. a = {1, 3 | 2, 6}: R = 3, residuals -2, 0, -1, 3: per pair
// 4/3 x 14; cluster sums -2, 2: 16; 16 / (56/3) = 6/7.
TEST(StatisticsTest, DesignEffectOfTheRatio) {
  const ClusterLabels clusters = {"x", "x", "y", "y"};
  EXPECT_NEAR(RatioDesignEffect({1, 1, 3, 3}, {1, 1, 1, 1}, clusters), 3.0, 1e-12);
  EXPECT_NEAR(RatioDesignEffect({1, 3, 2, 6}, {1, 1, 1, 1}, clusters), 6.0 / 7, 1e-12);
  EXPECT_NEAR(MeanDesignEffect({1, 1, 3, 3}, clusters), 3.0, 1e-12);
  // Every pair its own cluster: 1.
  EXPECT_NEAR(RatioDesignEffect({1, 3, 2, 6}, {2, 1, 1, 3}, {}), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(RatioDesignEffect({1, 2}, {1, 2}, {"x", "y"})));  // residuals all 0
  EXPECT_TRUE(std::isnan(MeanDesignEffect({1, 2}, {"x", "x"})));           // one cluster
}

// a = 0.9 b, b = 1..5, five clusters. Non-inferiority at +3%: a - 1.03 b = -0.13 b < 0 in every
// cluster, and only the observed pattern (1 of 32) has a sum at most the observed. Equivalence
// within (-20%, +3%): a - 0.8 b = 0.1 b > 0, again 1 of 32; TOST p is the larger, 1/32. Within
// (-5%, +3%) the lower side fails: a - 0.95 b < 0 everywhere, P(sum >= observed) = 1.
TEST(StatisticsTest, TwoOneSidedTestsOfTheRatio) {
  const std::vector<double> b = {1, 2, 3, 4, 5};
  std::vector<double> a;
  for (double x : b) a.push_back(0.9 * x);
  const EquivalenceTest upper = RatioEquivalenceTest(a, b, {}, -INFINITY, 0.03);
  EXPECT_DOUBLE_EQ(upper.p_upper, 1.0 / 32);
  EXPECT_DOUBLE_EQ(upper.p_lower, 0.0);
  EXPECT_DOUBLE_EQ(upper.p, 1.0 / 32);
  EXPECT_TRUE(upper.Shown());
  const EquivalenceTest both = RatioEquivalenceTest(a, b, {}, -0.2, 0.03);
  EXPECT_DOUBLE_EQ(both.p_lower, 1.0 / 32);
  EXPECT_DOUBLE_EQ(both.p, 1.0 / 32);
  const EquivalenceTest narrow = RatioEquivalenceTest(a, b, {}, -0.05, 0.03);
  EXPECT_DOUBLE_EQ(narrow.p_lower, 1.0);
  EXPECT_FALSE(narrow.Shown());
  // Clustered into one unit, no test can reach 5%: 2 patterns.
  const EquivalenceTest one = RatioEquivalenceTest(a, b, {"w", "w", "w", "w", "w"}, -0.2, 0.03);
  EXPECT_DOUBLE_EQ(one.p, 0.5);
  const PairedChange change = ComparePaired(a, b, {}, 0.03);
  EXPECT_DOUBLE_EQ(change.margin_test.p, 1.0 / 32);
  EXPECT_DOUBLE_EQ(change.permutation_p, 2.0 / 32);
  EXPECT_EQ(change.clusters, 5);
}

// 20 of 20 for both: Wilson's 90% lower bound of 20/20 is 1 / (1 + z^2 / 20) = 0.88084 with
// z = 1.644854, phi = 0 (no discordance, no failures), so the difference's interval is
// +-(1 - 0.88084): a tie at the ceiling cannot show equivalence within 5 points. 30 both, 6 only
// the first, 2 only the second, 2 neither (n 40): 0.10 [-0.04093, +0.24481], phi = 0.25
// (computed by hand from Newcombe's formulas).
TEST(StatisticsTest, NewcombeIntervalOfPairedProportions) {
  const double z90 = 1.644854;
  const Interval tie = NewcombePairedDifference(20, 0, 0, 0, z90);
  const double half = 1 - 1 / (1 + z90 * z90 / 20);
  EXPECT_NEAR(tie.low, -half, 1e-6);
  EXPECT_NEAR(tie.high, half, 1e-6);
  EXPECT_GT(half, 0.05);
  const Interval mixed = NewcombePairedDifference(30, 6, 2, 2, 1.959964);
  EXPECT_NEAR(mixed.low, -0.040927, 1e-5);
  EXPECT_NEAR(mixed.high, 0.244811, 1e-5);
  // Fewer effective pairs, a wider interval.
  const Interval halved = NewcombePairedDifference(15, 3, 1, 1, 1.959964);
  EXPECT_LT(halved.low, mixed.low);
  EXPECT_GT(halved.high, mixed.high);
  EXPECT_TRUE(std::isnan(NewcombePairedDifference(0, 0, 0, 0).low));
  // 4 both, 6 neither, no discordant pair (n 10): method 10's phi would be 1 and the interval
  // +-0.043, "equivalent" from 10 flights; with phi 0 it is +-sqrt((0.4 - l)^2 + (u - 0.4)^2)
  // with Wilson's 90% interval of 4/10, [l, u] = [0.194227, 0.648361]: +-0.3225.
  const Interval ties = NewcombePairedDifference(4, 0, 0, 6, z90);
  const double width = std::sqrt(std::pow(0.4 - 0.194227, 2) + std::pow(0.648361 - 0.4, 2));
  EXPECT_NEAR(ties.high, width, 1e-4);
  EXPECT_NEAR(ties.low, -width, 1e-4);
  EXPECT_GT(ties.high, 0.3);
}

}  // namespace
}  // namespace warmstart::reports
