// The verdict rule on numbers computed by hand.
#include "results/verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hst::verdict {
namespace {

constexpr std::size_t kCost = index(Criterion::kClosedLoopCost);
constexpr std::size_t kTrack = index(Criterion::kTracking);

Run run(double cost, double error = 0.1, double median_time = 1e-5, double suboptimality = 0.0) {
  return {.error = error,
          .cost = cost,
          .ok = true,
          .suboptimality = suboptimality,
          .median_time = median_time,
          .p999_time = 2 * median_time,
          .max_time = 3 * median_time,
          .max_iterations = 5,
          .motor_displacement = 0.7,
          .mean_pressure = 3.5e6};
}

// One run per seed 1.. with these closed-loop costs (error 0.1 unless given).
Candidate on_seeds(const std::string& name, const std::vector<double>& costs,
                   double median_time = 1e-5, std::vector<double> errors = {}) {
  Candidate c{name, {}};
  for (std::size_t i = 0; i < costs.size(); ++i) {
    c.runs[{"nominal", static_cast<unsigned>(i + 1)}] =
        run(costs[i], errors.empty() ? 0.1 : errors[i], median_time);
  }
  return c;
}

const Ranked& named(const Verdict& v, const std::string& name) {
  for (const Ranked& r : v.ranked) {
    if (r.name == name) return r;
  }
  throw std::logic_error("no " + name);
}

// Eight seeds, best mean 100 (margin 5): b is 1 above on every seed but for
// +-0.1 (equivalent), c 20 above (worse), d 5 above +- 4 (on the margin:
// undetermined).
std::vector<Candidate> three_classes() {
  const std::vector<double> base{100, 101, 99, 100, 102, 98, 100, 100};
  const auto shifted = [&](double by, double wobble) {
    std::vector<double> out;
    for (std::size_t i = 0; i < base.size(); ++i)
      out.push_back(base[i] + by + (i % 2 ? wobble : -wobble));
    return out;
  };
  return {on_seeds("a", base), on_seeds("b", shifted(1, 0.1)), on_seeds("c", shifted(20, 0.1)),
          on_seeds("d", shifted(5, 4))};
}

TEST(Verdict, RanksOnlyOnSharedRunsAndMarksTheOthers) {
  Candidate a = on_seeds("a", {1.0, 1.1, 0.9});
  Candidate b = on_seeds("b", {2.0, 2.1, 1.9});
  Candidate c = on_seeds("c", {0.1});  // one seed only: not ranked against three
  b.runs[{"draw=1", 1}] = run(0.01);   // an extra plant is left out, not averaged in
  const Verdict v = decide({a, b, c}, {});
  ASSERT_EQ(v.shared.size(), 3u);
  ASSERT_EQ(v.unranked.size(), 1u);
  EXPECT_EQ(v.unranked[0], std::make_pair(std::string("c"), 1));
  ASSERT_EQ(v.ranked.size(), 2u);
  EXPECT_EQ(v.ranked[0].name, "a");
  EXPECT_NEAR(v.ranked[1].mean[kCost].mean, 2.0, 1e-12);  // the draw's 0.01 not in it
  EXPECT_EQ(v.evidence, Evidence::kStatistical);
}

TEST(Verdict, HolmAdjustedBoundsGiveTheThreeClasses) {
  const Verdict v = decide(three_classes(), {});
  const Comparison& b = named(v, "b").versus_best[kCost];
  const Comparison& c = named(v, "c").versus_best[kCost];
  const Comparison& d = named(v, "d").versus_best[kCost];
  EXPECT_EQ(named(v, "a").versus_best[kCost].verdict, Class::kBest);
  EXPECT_NEAR(b.margin, 5.0, 1e-12);  // 5 % of the best mean, 100
  EXPECT_NEAR(b.difference.mean, 1.0, 1e-12);
  EXPECT_EQ(b.verdict, Class::kEquivalent);
  EXPECT_EQ(c.verdict, Class::kWorse);
  EXPECT_EQ(d.verdict, Class::kUndetermined);
  EXPECT_NEAR(d.difference.mean, 5.0, 1e-12);
  EXPECT_EQ(d.runs_to_decide, 0);  // exactly on the margin: no run count decides it
  // Holm over the three: b's p-value (tiny) times 3, then d's 0.5 (t = 0)
  // times 2.
  EXPECT_NEAR(d.p_equivalent, 1.0, 1e-9);
  EXPECT_LT(b.p_equivalent, 1e-6);
  // Equal times: the recommendation is the lowest cost of the best and b.
  EXPECT_EQ(v.ranked[v.of(Criterion::kClosedLoopCost).recommended].name, "a");
}

TEST(Verdict, AnUndeterminedComparisonSaysHowManyRunsWouldDecide) {
  std::vector<Candidate> c = three_classes();
  for (auto& [key, r] : c[3].runs) r.cost -= 2.0;  // d: 3 above the best, +- 4
  const Verdict v = decide(c, {});
  const Comparison& d = named(v, "d").versus_best[kCost];
  EXPECT_EQ(d.verdict, Class::kUndetermined);
  // spread s = 4 sqrt(8/7) = 4.276; gap 2; Bonferroni alpha 0.05 / 3:
  // t(n - 1, 1 - 0.0167) s / sqrt(n) is 2.2703 * 4.276 / sqrt(23) = 2.024 at
  // n = 23 and 2.2637 * 4.276 / sqrt(24) = 1.976 at n = 24.
  EXPECT_EQ(d.runs_to_decide, 24);
}

TEST(Verdict, TheCheapestEquivalentIsRecommendedByThePairedTimeRatio) {
  std::vector<Candidate> c = three_classes();
  c[1] = on_seeds("b", {101, 102, 100, 101, 103, 99, 101, 101}, 0.5e-5);  // half a's time
  const Verdict v = decide(c, {});
  const Choice& cost = v.of(Criterion::kClosedLoopCost);
  EXPECT_EQ(v.ranked[cost.cheapest].name, "b");
  EXPECT_EQ(v.ranked[cost.recommended].name, "b");
  EXPECT_NEAR(time_ratio(named(v, "a"), named(v, "b")).mean, 2.0, 1e-12);
  // Within 10 % on every run (ratios 1.02 .. 1.05), a is as cheap, and the
  // more accurate of the two is recommended.
  int seed = 0;
  for (auto& [key, r] : c[0].runs) r.median_time = 0.5e-5 * (1.02 + 0.01 * (seed++ % 4));
  const Verdict tie = decide(c, {});
  EXPECT_EQ(tie.of(Criterion::kClosedLoopCost).as_cheap.size(), 2u);
  EXPECT_EQ(tie.ranked[tie.of(Criterion::kClosedLoopCost).recommended].name, "a");
}

TEST(Verdict, ADeterministicComparisonIsExact) {
  Rules rules;
  rules.deterministic = true;
  const Verdict v =
      decide({on_seeds("a", {100}, 2e-5), on_seeds("b", {104}, 1e-5), on_seeds("c", {106}, 0.5e-5)},
             rules);
  EXPECT_EQ(v.evidence, Evidence::kDeterministic);
  EXPECT_EQ(named(v, "b").versus_best[kCost].verdict, Class::kEquivalent);   // 4 <= 5
  EXPECT_EQ(named(v, "c").versus_best[kCost].verdict, Class::kWorse);        // 6 > 5
  EXPECT_TRUE(std::isnan(named(v, "b").versus_best[kCost].difference.low));  // no interval
  EXPECT_EQ(v.ranked[v.of(Criterion::kClosedLoopCost).recommended].name, "b");
}

TEST(Verdict, FewerThanThreeRunsMakeNoClaim) {
  const Verdict one = decide({on_seeds("a", {100}), on_seeds("b", {200})}, {});
  EXPECT_EQ(one.evidence, Evidence::kOneRun);
  EXPECT_EQ(one.of(Criterion::kClosedLoopCost).recommended, -1);
  EXPECT_EQ(one.of(Criterion::kClosedLoopCost).best, 0);
  EXPECT_EQ(named(one, "b").versus_best[kCost].verdict, Class::kUndetermined);
  const Verdict two = decide({on_seeds("a", {100, 101}), on_seeds("b", {200, 202})}, {});
  EXPECT_EQ(two.evidence, Evidence::kTooFew);
  EXPECT_EQ(two.of(Criterion::kTracking).recommended, -1);
}

TEST(Verdict, MeetsTheTargetOnTheUpperBoundOfTheMeanError) {
  // Errors 0.35 .. 0.55: mean 0.45 within 0.5, upper 95 % bound 0.45 +
  // 2.3534 * 0.0408 = 0.546 beyond it.
  const Candidate a = on_seeds("a", {1, 1, 1, 1}, 1e-5, {0.35, 0.45, 0.55, 0.45});
  const Candidate b = on_seeds("b", {2, 2, 2, 2}, 1e-5, {0.30, 0.31, 0.29, 0.30});
  const Verdict v = decide({a, b}, {});
  EXPECT_FALSE(named(v, "a").meets);
  EXPECT_TRUE(named(v, "b").meets);
  EXPECT_EQ(v.ranked[v.of(Criterion::kClosedLoopCost).recommended].name, "b");
  EXPECT_EQ(named(v, "a").versus_best[kCost].verdict, Class::kFailsTargets);
}

TEST(Verdict, RunsNotOkAreARateWithClopperPearsonBounds) {
  Candidate a = on_seeds("a", {1, 1, 1, 1, 1, 1, 1, 1});
  a.runs.begin()->second.ok = false;
  const Verdict v = decide({a}, {});
  EXPECT_EQ(v.ranked[0].not_ok.k, 1);
  EXPECT_EQ(v.ranked[0].not_ok.n, 8);
  EXPECT_NEAR(v.ranked[0].not_ok.high, 0.5265, 1e-4);  // 1 of 8, the exact bound
  EXPECT_FALSE(v.ranked[0].meets);
}

TEST(Verdict, TheTradeOffNamesBothRecommendationsInTheRigsTerms) {
  // a: lower cost, worse tracking; b: 25 % higher cost, tracks 0.05 better at 30 % more pressure.
  Candidate a = on_seeds("a", {100, 101, 99, 100}, 1e-5, {0.15, 0.16, 0.14, 0.15});
  Candidate b = on_seeds("b", {125, 126, 124, 125}, 1e-5, {0.10, 0.11, 0.09, 0.10});
  for (auto& [key, r] : b.runs) r.mean_pressure = 3.5e6 * 1.3, r.motor_displacement = 0.5;
  const Verdict v = decide({a, b}, {});
  const auto t = trade_off(v);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->cost->name, "a");
  EXPECT_EQ(t->tracking->name, "b");
  EXPECT_NEAR(t->error_gain.mean, 0.05, 1e-12);
  EXPECT_EQ(t->error_gain.n, 4);  // paired on the shared runs
  EXPECT_NEAR(t->cost_excess.mean, 25.0, 1e-12);
  EXPECT_NEAR(t->error_margin, 0.05 * 0.10, 1e-12);  // 5 % of the best error, b's
  EXPECT_NEAR(t->cost_margin, 0.05 * 100.0, 1e-12);  // 5 % of the best cost, a's
  EXPECT_NEAR(t->cost_increase, 0.25, 1e-12);
  EXPECT_NEAR(t->pressure_increase, 0.30, 1e-12);
  EXPECT_NEAR(t->tracking->motor_displacement, 0.5, 1e-12);
  // One recommendation for both: no trade-off.
  EXPECT_FALSE(trade_off(decide({a}, {})).has_value());
}

TEST(Verdict, AFormulationFindingNeedsOneOcpAndAnEffectBeyondTheMargin) {
  // Tracking: the one at the optimum 0.13, the early stop 0.09 (31 % better,
  // margin 5 % of 0.13 = 0.0065).
  auto with = [](std::string name, std::vector<double> errors, double suboptimality,
                 std::string formulation) {
    Candidate c = on_seeds(name, {1, 1, 1, 1}, 1e-5, errors);
    for (auto& [key, r] : c.runs) r.suboptimality = suboptimality;
    c.formulation = formulation;
    return c;
  };
  const Candidate optimum = with("exact", {0.13, 0.14, 0.13, 0.12}, 0.0, "N 5");
  const Candidate early = with("early_stop", {0.09, 0.10, 0.09, 0.08}, 0.2, "N 5");
  const std::vector<BeatsOptimum> beats = beats_optimum(decide({optimum, early}, {}));
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_EQ(beats[0].above, "early_stop");
  EXPECT_EQ(beats[0].optimum, "exact");
  EXPECT_EQ(beats[0].criterion, Criterion::kTracking);
  EXPECT_NEAR(beats[0].difference.mean, -0.04, 1e-12);
  // Another OCP's optimum is no reference: refused.
  const Candidate other_ocp = with("early_stop", {0.09, 0.10, 0.09, 0.08}, 0.2, "N 5, rate");
  EXPECT_TRUE(beats_optimum(decide({optimum, other_ocp}, {})).empty());
  // Better, and told apart, but by less than the margin: no finding.
  const Candidate slightly = with("early_stop", {0.126, 0.136, 0.126, 0.116}, 0.2, "N 5");
  EXPECT_TRUE(beats_optimum(decide({optimum, slightly}, {})).empty());
}

TEST(Verdict, BelowTheReferenceIsNeverAtTheOptimum) {
  Candidate a = on_seeds("a", {1, 1, 1});
  for (auto& [key, r] : a.runs) r.suboptimality = -1e-3, r.below_reference = 4;
  const Verdict v = decide({a}, {});
  EXPECT_FALSE(v.ranked[0].at_optimum());
  EXPECT_FALSE(v.ranked[0].above_optimum());
  EXPECT_EQ(v.ranked[0].below_reference, 12);
}

TEST(Verdict, ACriterionWithoutFiniteValuesRecommendsNothingAndSaysWhy) {
  const double inf = std::numeric_limits<double>::infinity();
  const Verdict v = decide({on_seeds("a", {inf, inf, inf}, 1e-5, {0.1, 0.1, 0.1}),
                            on_seeds("b", {std::nan(""), 1.0, 1.0}, 2e-5, {0.2, 0.2, 0.2})},
                           {});
  const Choice& cost = v.of(Criterion::kClosedLoopCost);
  EXPECT_EQ(cost.best, -1);
  EXPECT_EQ(cost.recommended, -1);
  EXPECT_TRUE(cost.no_finite_value);
  const Choice& tracking = v.of(Criterion::kTracking);
  EXPECT_FALSE(tracking.no_finite_value);
  ASSERT_GE(tracking.best, 0);
  EXPECT_EQ(v.ranked[tracking.best].name, "a");
}

TEST(Verdict, ThePrimaryCriterionOrdersTheTable) {
  const Candidate a = on_seeds("a", {100, 100, 100}, 1e-5, {0.3, 0.3, 0.3});
  const Candidate b = on_seeds("b", {200, 200, 200}, 1e-5, {0.1, 0.1, 0.1});
  EXPECT_EQ(decide({b, a}, {}).ranked[0].name, "a");
  Rules tracking;
  tracking.primary = Criterion::kTracking;
  EXPECT_EQ(decide({a, b}, tracking).ranked[0].name, "b");
  EXPECT_EQ(decide({a, b}, tracking).ranked[0].versus_best[kTrack].verdict, Class::kBest);
}

}  // namespace
}  // namespace hst::verdict
