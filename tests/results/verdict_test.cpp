// The verdict rule on numbers computed by hand.
#include "results/verdict.hpp"

#include <gtest/gtest.h>

namespace hst::verdict {
namespace {

Run run(double error, double solve_time = 1e-5, double suboptimality = 0.0, bool ok = true) {
  return {.error = error,
          .ok = ok,
          .deadline_misses = 0,
          .chatter = false,
          .suboptimality = suboptimality,
          .solve_times = std::vector<double>(50, solve_time)};
}

Candidate on_seeds(const std::string& name, const std::vector<double>& errors,
                   double solve_time = 1e-5, double suboptimality = 0.0) {
  Candidate c{name, {}};
  for (std::size_t i = 0; i < errors.size(); ++i) {
    c.runs[{"nominal", static_cast<unsigned>(i + 1)}] = run(errors[i], solve_time, suboptimality);
  }
  return c;
}

TEST(Verdict, StudentQuantilesAreTheTabulatedOnes) {
  EXPECT_DOUBLE_EQ(t_quantile_975(4), 2.776);
  EXPECT_NEAR(t_quantile_975(31), 2.0395, 1e-4);  // the expansion, beside the table's end
  EXPECT_NEAR(t_quantile_975(120), 1.9799, 1e-4);
  EXPECT_TRUE(std::isnan(t_quantile_975(0)));
}

TEST(Verdict, MeanIntervalByHand) {
  const Interval i = mean_interval({1, 2, 3, 4, 5, std::nan("")});
  EXPECT_EQ(i.n, 5);
  EXPECT_DOUBLE_EQ(i.mean, 3.0);
  // s = sqrt(2.5), s / sqrt(5) = sqrt(0.5), times t(4) = 2.776.
  EXPECT_NEAR(i.high - 3.0, 2.776 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(3.0 - i.low, 2.776 * std::sqrt(0.5), 1e-12);
  EXPECT_TRUE(std::isnan(mean_interval({2.0}).low));  // no spread from one value
}

TEST(Verdict, QuantileIntervalIsTheOrderStatistics) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const Interval median = quantile_interval(v, 0.5);
  // Ranks 50 -+ 1.96 * 5 = 40.2 .. 59.8: the 40th and 60th smallest.
  EXPECT_EQ(median.mean, 50.0);
  EXPECT_EQ(median.low, 40.0);
  EXPECT_EQ(median.high, 60.0);
}

TEST(Verdict, RanksOnlyOnSharedRunsAndMarksTheOthers) {
  Candidate a = on_seeds("a", {1.0, 1.1, 0.9});
  Candidate b = on_seeds("b", {2.0, 2.1, 1.9});
  Candidate c = on_seeds("c", {0.1});  // one seed only: not ranked against three
  b.runs[{"draw=1", 1}] = run(0.01);   // an extra plant is left out, not averaged in
  const Verdict v = decide({a, b, c}, 10.0);
  ASSERT_EQ(v.shared.size(), 3u);
  ASSERT_EQ(v.unranked.size(), 1u);
  EXPECT_EQ(v.unranked[0], std::make_pair(std::string("c"), 1));
  ASSERT_EQ(v.ranked.size(), 2u);
  EXPECT_EQ(v.ranked[0].name, "a");
  EXPECT_NEAR(v.ranked[1].error.mean, 2.0, 1e-12);  // the draw's 0.01 not in it
  EXPECT_TRUE(v.ranked[0].top);
  EXPECT_FALSE(v.ranked[1].top);  // paired difference 1.0 on every seed
  EXPECT_EQ(v.recommended, 0);
}

TEST(Verdict, ANoisyDifferenceGivesATopGroupOfTwoAndTheCheaperIsRecommended) {
  // b is 0.01 less accurate on average, but the paired differences
  // (+0.05, -0.04, +0.02) have the interval 0.01 -+ 4.303 * 0.0265: a tie.
  const Candidate accurate = on_seeds("accurate_slow", {0.50, 0.60, 0.55}, 1e-3);
  const Candidate cheap = on_seeds("cheap", {0.55, 0.56, 0.57}, 1e-5);
  const Candidate worse = on_seeds("worse", {0.90, 1.00, 0.95}, 1e-6);
  const Verdict v = decide({accurate, cheap, worse}, 10.0);
  ASSERT_EQ(v.ranked.size(), 3u);
  EXPECT_EQ(v.ranked[0].name, "accurate_slow");
  EXPECT_TRUE(v.ranked[1].top);
  EXPECT_NEAR(v.ranked[1].versus_best.mean, 0.01, 1e-12);
  EXPECT_FALSE(v.ranked[2].top);
  ASSERT_EQ(v.recommended, 1);
  EXPECT_EQ(v.ranked[v.recommended].name, "cheap");
}

TEST(Verdict, NoRecommendationWhenNoneMeetsTheTarget) {
  const Verdict v = decide({on_seeds("a", {1.0, 1.2}), on_seeds("b", {2.0, 2.2})}, 0.5);
  EXPECT_EQ(v.recommended, -1);
  EXPECT_FALSE(v.ranked[0].meets);
}

TEST(Verdict, AConfigurationAboveTheOptimumThatTracksBetterIsNamed) {
  const Candidate optimum = on_seeds("exact", {0.13, 0.14, 0.13, 0.12}, 1e-5, 0.0);
  const Candidate early = on_seeds("early_stop", {0.09, 0.10, 0.09, 0.08}, 1e-5, 0.2);
  const Verdict v = decide({optimum, early}, 10.0);
  const std::vector<BeatsOptimum> beats = beats_optimum(v);
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_EQ(beats[0].above, "early_stop");
  EXPECT_EQ(beats[0].optimum, "exact");
  EXPECT_TRUE(beats[0].tracks_better);
  EXPECT_NEAR(beats[0].difference.mean, -0.04, 1e-12);
  // The other way round (the optimum tracks better) names nothing.
  const Candidate bad_early = on_seeds("early_stop", {0.19, 0.20, 0.19, 0.18}, 1e-5, 0.2);
  EXPECT_TRUE(beats_optimum(decide({optimum, bad_early}, 10.0)).empty());
}

// Three formulations at the optimum, one configuration above it: the best
// at the optimum, the fewest chattering and lost runs (ties listed), and
// the paired difference of the one above against the best, by hand.
TEST(Verdict, FormulationsNameTheBestAtTheOptimumAndCompareItWithTheOneAbove) {
  Candidate plain = on_seeds("plain", {0.14, 0.15, 0.14, 0.13});
  Candidate rate = on_seeds("rate", {0.11, 0.12, 0.11, 0.10});
  Candidate long_rate = on_seeds("long_rate", {0.12, 0.12, 0.12, 0.12});
  const Candidate early = on_seeds("early_stop", {0.09, 0.10, 0.08, 0.09}, 1e-5, 0.2);
  for (auto& [key, r] : plain.runs) r.chatter = true;
  plain.runs.begin()->second.ok = false;
  rate.runs.begin()->second.chatter = true;
  plain.formulation = "N 5";
  rate.formulation = "N 5, rate";
  long_rate.formulation = "N 10, rate";
  const Formulations f = formulations(decide({plain, rate, long_rate, early}, 10.0));
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(f.formulations, 3);
  ASSERT_TRUE(f.best.has_value());
  EXPECT_EQ(f.best->name, "rate");
  ASSERT_TRUE(f.above.has_value());
  EXPECT_EQ(f.above->name, "early_stop");
  // early - rate per run: -0.02, -0.02, -0.03, -0.01
  EXPECT_NEAR(f.above_minus_best.mean, -0.02, 1e-12);
  EXPECT_EQ(f.above_minus_best.n, 4);
  EXPECT_TRUE(f.above_minus_best.high < 0.0);
  EXPECT_EQ(f.fewest_chattering, 0);
  EXPECT_EQ(f.calmest, std::vector<std::string>{"long_rate"});
  EXPECT_EQ(f.fewest_not_ok, 0);
  EXPECT_EQ(f.safest, (std::vector<std::string>{"rate", "long_rate"}));
  // Two solvers of one formulation are one formulation.
  Candidate other_solver = rate;
  other_solver.name = "rate_by_another_solver";
  EXPECT_EQ(formulations(decide({plain, rate, other_solver}, 10.0)).formulations, 2);
  // Nothing above the optimum: no comparison.
  EXPECT_FALSE(formulations(decide({plain, rate}, 10.0)).above.has_value());
}

}  // namespace
}  // namespace hst::verdict
