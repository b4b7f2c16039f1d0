// The closed loop's reference optimum: checked against the best known
// solution of experiments/best_known.hpp (Ipopt at tol 1e-10 and
// projected_newton from several starts), which it did not produce.
#include "experiments/step_optimum.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../core/random_instances.hpp"
#include "experiments/best_known.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst {
namespace {

TEST(StepOptimum, RelativeSuboptimalityIsTheOpenLoopDefinition) {
  EXPECT_DOUBLE_EQ(relative_suboptimality(3.0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(relative_suboptimality(-1.0, -2.0), 0.5);  // |J*| in the denominator
  EXPECT_DOUBLE_EQ(relative_suboptimality(1e-12, 0.0), 1.0);  // floored at 1e-12
  EXPECT_TRUE(std::isnan(relative_suboptimality(1.0, std::nan(""))));
}

TEST(StepOptimum, MatchesTheBestKnownCostAndMeasuresAnEarlyStop) {
  std::mt19937 rng(7);
  CoordinateNewton one_sweep({.sweeps = 1, .initial_guess = InitialGuess::kZeros});
  StepOptimumSearch search;
  BestKnownSearch best_known;
  int compared = 0;
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    for (int i = 0; i < 6; ++i) {
      const Ocp ocp(
          testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 5));
      const SolveResult answer = one_sweep.solve(ocp);
      const StepOptimum optimum = search.find(ocp, answer, std::nullopt);
      const BestKnown reference = best_known.find(ocp);
      ASSERT_TRUE(reference.result.has_value());
      ASSERT_TRUE(std::isfinite(optimum.cost));
      // Not above the independent reference, and below the early stop.
      EXPECT_LE(optimum.cost, reference.result->cost * (1.0 + 1e-9) + 1e-12);
      EXPECT_LE(optimum.cost, answer.cost);
      EXPECT_NEAR(optimum.suboptimality,
                  (answer.cost - reference.result->cost) / std::abs(reference.result->cost),
                  1e-6 * std::max(1.0, optimum.suboptimality));
      EXPECT_GT(optimum.suboptimality, 1e-6);  // one sweep from zero stops far from J*
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);
}

TEST(StepOptimum, AnOptimalAnswerHasNoSuboptimality) {
  std::mt19937 rng(3);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                            Discretisation::kHeun, 5));
  BestKnownSearch best_known;
  const BestKnown reference = best_known.find(ocp);
  ASSERT_TRUE(reference.result.has_value());
  StepOptimumSearch search;
  const StepOptimum optimum = search.find(ocp, *reference.result, std::nullopt);
  EXPECT_NEAR(optimum.suboptimality, 0.0, 1e-9);
}

TEST(StepOptimum, NoAnswerGivesNoSuboptimality) {
  std::mt19937 rng(5);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kTorque,
                                                            Discretisation::kHeun, 5));
  SolveResult nothing;  // no point: a failed solve
  StepOptimumSearch search;
  const StepOptimum optimum = search.find(ocp, nothing, Eigen::VectorXd(ocp.lower_bounds()));
  EXPECT_TRUE(std::isfinite(optimum.cost));  // found from the warm start alone
  EXPECT_TRUE(std::isnan(optimum.suboptimality));
}

// Steps whose warm start lies in another basin than the lowest optimum
// found: velocity at N = 10 with the reference moved to 2 or 4 times the
// current speed and no weight on the displacements (w3 = w4 = 0), warm
// started from a random point. The reference must come from the start at
// zeros, and the warm basin's answer must show its suboptimality, not 0.
TEST(StepOptimum, FindsTheOptimumOutsideTheWarmStartsBasin) {
  std::mt19937 rng(11);
  ProjectedNewton newton({.tolerance = 1e-10, .max_iterations = 200});
  StepOptimumSearch search;
  int found = 0;
  for (int i = 0; i < 300 && found < 3; ++i) {
    OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                  Discretisation::kHeun, 10);
    for (double& r : d.reference) r *= i % 2 ? 2.0 : 4.0;
    d.cost.weights.w3 = d.cost.weights.w4 = 0.0;
    const Ocp ocp(d);
    const Eigen::VectorXd warm = testing_support::random_interior_point(rng, ocp);
    const SolveResult in_basin = newton.solve(ocp, warm);
    const SolveResult from_zeros = newton.solve(ocp);
    if (in_basin.status != SolveStatus::kConverged || from_zeros.status != SolveStatus::kConverged ||
        !(in_basin.cost > from_zeros.cost * (1.0 + 1e-5))) {
      continue;  // one basin, or the warm one is the lower: not this test's case
    }
    ++found;
    // Without the start from zeros the search sees the warm basin only.
    EXPECT_NEAR(search.find(ocp, in_basin, warm, {false, false}).suboptimality, 0.0, 1e-9);
    const StepOptimum full = search.find(ocp, in_basin, warm);
    EXPECT_LE(full.cost, from_zeros.cost * (1.0 + 1e-9));
    EXPECT_NEAR(full.suboptimality, relative_suboptimality(in_basin.cost, full.cost), 1e-12);
    EXPECT_GT(full.suboptimality, 1e-5);
  }
  EXPECT_EQ(found, 3) << "fewer than three steps with two basins among 300";
}

}  // namespace
}  // namespace hst
