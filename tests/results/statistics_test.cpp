// The statistics module on numbers computed by hand (and Boost.Math's
// quantiles against the printed tables).
#include "results/statistics.hpp"

#include <gtest/gtest.h>

namespace hst::stats {
namespace {

TEST(Statistics, StudentQuantilesAreThePrintedOnes) {
  EXPECT_NEAR(t_quantile(0.975, 4), 2.7764, 1e-4);
  EXPECT_NEAR(t_quantile(0.95, 4), 2.1318, 1e-4);
  EXPECT_NEAR(t_quantile(0.975, 120), 1.9799, 1e-4);
  EXPECT_TRUE(std::isnan(t_quantile(0.975, 0)));
}

TEST(Statistics, MeanIntervalAndOneSidedBoundByHand) {
  const Interval i = mean_interval({1, 2, 3, 4, 5, std::nan("")});
  EXPECT_EQ(i.n, 5);
  EXPECT_DOUBLE_EQ(i.mean, 3.0);
  // s = sqrt(2.5), s / sqrt(5) = sqrt(0.5); t(4) at 97.5 % and 95 %.
  EXPECT_NEAR(i.standard_error, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(i.high - 3.0, 2.776445 * std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(i.upper(), 3.0 + 2.131847 * std::sqrt(0.5), 1e-6);
  EXPECT_TRUE(std::isnan(mean_interval({2.0}).low));  // no spread from one value
}

TEST(Statistics, QuantilesAreTheLowerEmpiricalOnes) {
  EXPECT_EQ(quantile({3, 1, 2, 4}, 0.5), 2.0);  // the lower middle one
  EXPECT_EQ(quantile({3, 1, 2, 4}, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Statistics, PairedDifferencesUseTheSharedFiniteRunsOnly) {
  const Paired a{{{"nominal", 1}, 1.0}, {{"nominal", 2}, 2.0}, {{"nominal", 3}, std::nan("")}};
  const Paired b{{{"nominal", 1}, 0.5}, {{"nominal", 2}, 1.0}, {{"other", 1}, 9.0}};
  EXPECT_EQ(paired_differences(a, b), (std::vector<double>{0.5, 1.0}));
}

TEST(Statistics, HolmAdjustsStepDownInTheInputsOrder) {
  // Sorted 0.01, 0.03, 0.04, 0.20 times 4, 3, 2, 1: 0.04, 0.09, 0.08 -> 0.09 (monotone), 0.20.
  const std::vector<double> adjusted = holm({0.01, 0.04, 0.03, 0.20});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.04, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.09, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.09, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.20, 1e-15);
  EXPECT_EQ(holm({0.6, 0.5}), (std::vector<double>{1.0, 1.0}));  // capped at 1
}

TEST(Statistics, ClopperPearsonByHand) {
  // 0 of 8: the upper bound solves (1 - p)^8 = 0.025.
  const Rate none = clopper_pearson(0, 8);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 1.0 - std::pow(0.025, 1.0 / 8.0), 1e-12);
  EXPECT_NEAR(none.high, 0.3694, 1e-4);
  // 1 of 10: the lower bound solves 1 - (1 - p)^10 = 0.025; the upper is the
  // printed 0.4450.
  const Rate one = clopper_pearson(1, 10);
  EXPECT_NEAR(one.low, 1.0 - std::pow(0.975, 0.1), 1e-12);
  EXPECT_NEAR(one.high, 0.4450, 1e-4);
  EXPECT_EQ(clopper_pearson(5, 5).high, 1.0);
  EXPECT_TRUE(std::isnan(clopper_pearson(1, 0).low));
}

TEST(Statistics, OneSidedPValuesAgainstAMargin) {
  const Interval i = mean_interval({1, 2, 3, 4, 5});
  // t = (3 - 4.5) / sqrt(0.5) = -2.1213 with 4 dof: P(T <= t) = 0.0506.
  EXPECT_NEAR(p_below(i, 4.5), 0.0506, 1e-4);
  EXPECT_NEAR(p_above(i, 4.5), 1.0 - 0.0506, 1e-4);
  EXPECT_EQ(p_below(mean_interval({1.0}), 4.5), 1.0);  // no spread: no evidence
}

TEST(Statistics, RunsToDecideFromTheSpread) {
  // Mean 0.02, spread 0.05, margin 0.05: t(n - 1, 95 %) 0.05 / sqrt(n) < 0.03
  // first holds at n = 10 (1.8331 / 3.1623 = 0.580; n = 9: 1.8595 / 3 = 0.620).
  Interval i;
  i.mean = 0.02, i.n = 4, i.standard_error = 0.05 / 2.0;
  EXPECT_EQ(runs_to_decide(i, 0.05, 0.05), 10);
  i.mean = 0.05;
  EXPECT_EQ(runs_to_decide(i, 0.05, 0.05), 0);  // on the margin: never
}

}  // namespace
}  // namespace hst::stats
