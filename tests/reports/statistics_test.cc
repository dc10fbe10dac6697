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

}  // namespace
}  // namespace warmstart::reports
