// The paper's coordinate-wise Newton-Raphson solver: against a fine grid
// search on N = 1, feasibility over thousands of random instances, the
// negative-curvature safeguard, and the budget and warm-start behaviour.
#include "solvers/coordinate_newton.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../core/random_instances.hpp"

namespace hst {
namespace {

// Lowest J over a grid on [eps_M, 1] x [-1, 1], refined twice around the best
// point: an upper bound on the true minimum, tight to about 1e-6 in u.
Eigen::VectorXd grid_search(const Ocp& ocp) {
  Eigen::Vector2d lower = ocp.lower_bounds(), upper = ocp.upper_bounds();
  Eigen::VectorXd best = lower;
  double best_cost = ocp.cost(best);
  for (int level = 0; level < 3; ++level) {
    const int points = 400;
    const Eigen::Vector2d spacing = (upper - lower) / points;
    Eigen::VectorXd u(2);
    for (int i = 0; i <= points; ++i) {
      for (int j = 0; j <= points; ++j) {
        u << lower[0] + i * spacing[0], lower[1] + j * spacing[1];
        const double J = ocp.cost(u);
        if (J < best_cost) {
          best_cost = J;
          best = u;
        }
      }
    }
    lower = (Eigen::Vector2d(best) - 2.0 * spacing).cwiseMax(ocp.lower_bounds());
    upper = (Eigen::Vector2d(best) + 2.0 * spacing).cwiseMin(ocp.upper_bounds());
  }
  return best;
}

class CoordinateNewtonOnTwoVariables : public testing::TestWithParam<Objective> {};

}  // namespace

void PrintTo(Objective objective, std::ostream* out) { *out << to_string(objective); }

namespace {

TEST_P(CoordinateNewtonOnTwoVariables, FindsTheGridSearchMinimum) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 6; ++trial) {
    const Ocp ocp(testing_support::random_definition(rng, GetParam(), Discretisation::kHeun, 1));
    const Eigen::VectorXd grid_best = grid_search(ocp);
    const double grid_cost = ocp.cost(grid_best);
    CoordinateNewton solver({.sweeps = 200});
    const SolveResult result = solver.solve(ocp);
    ASSERT_EQ(result.status, SolveStatus::kCompleted) << result.message;
    // Never worse than the grid (up to the grid's own resolution) ...
    EXPECT_LE(result.cost, grid_cost + 1e-9 * std::abs(grid_cost)) << "trial " << trial;
    // ... and at the same point.
    EXPECT_LT((result.u - grid_best).cwiseAbs().maxCoeff(), 1e-4) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(BothObjectives, CoordinateNewtonOnTwoVariables,
                         testing::Values(Objective::kVelocity, Objective::kTorque),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(CoordinateNewton, NeverLeavesTheBoundsOnRandomInstances) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> horizon(1, 10);
  std::uniform_int_distribution<int> sweeps(1, 5);
  std::uniform_real_distribution<double> log_perturbation(-7.0, -1.0);
  std::uniform_real_distribution<double> far(-3.0, 3.0);
  int instances = 0, started_outside = 0;
  for (Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    for (Discretisation d : {Discretisation::kEuler, Discretisation::kHeun, Discretisation::kRk4}) {
      for (int trial = 0; trial < 400; ++trial, ++instances) {
        const Ocp ocp(testing_support::random_definition(rng, objective, d, horizon(rng)));
        CoordinateNewtonOptions options{.sweeps = sweeps(rng),
                                        .perturbation = std::pow(10.0, log_perturbation(rng))};
        options.initial_guess = trial % 2 ? InitialGuess::kWarmStart : InitialGuess::kZeros;
        CoordinateNewton solver(options);
        Eigen::VectorXd guess(ocp.num_variables());  // far outside, on purpose
        for (Eigen::Index i = 0; i < guess.size(); ++i) guess[i] = far(rng);
        started_outside += ocp.max_bound_violation(guess) > 0.0;
        const SolveResult result = solver.solve(ocp, guess);
        ASSERT_TRUE(is_success(result.status)) << result.message;
        ASSERT_TRUE(result.u.allFinite());
        ASSERT_EQ(result.max_bound_violation, 0.0) << "instance " << instances;
      }
    }
  }
  // The warm starts did start outside the box (the zero starts do for u_M).
  EXPECT_GT(started_outside, instances / 4);
}

TEST(CoordinateNewton, SafeguardHandlesNegativeCurvature) {
  // Only the pump term, with a negative weight: J is strictly concave in u_P,
  // so eq. 16 has no minimiser; its minimum on the box is u_P = -1 throughout.
  OcpDefinition d;
  d.horizon = 5;
  d.reference = Eigen::VectorXd::Constant(5, 50.0);
  d.x0 << 1.0, 0.0, 1e6, 50.0;
  d.exogenous.omega_P = 73.3;
  d.cost.weights = {.w1 = 0.0, .w2 = 0.0, .w3 = 0.0, .w4 = -1e4, .p = 0.6};
  const Ocp ocp(d);
  CoordinateNewton solver({.sweeps = 3});
  const SolveResult result = solver.solve(ocp);
  EXPECT_GE(result.safeguarded_steps, 5);
  EXPECT_EQ(result.max_bound_violation, 0.0);
  EXPECT_TRUE(result.u.tail(5).isApprox(Eigen::VectorXd::Constant(5, -1.0)));
  EXPECT_LT(result.cost, ocp.cost(ocp.project(Eigen::VectorXd::Zero(10))));
}

TEST(CoordinateNewton, ExactAndCentralDifferenceDerivativesAgree) {
  std::mt19937 rng(5);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kVelocity, Discretisation::kHeun, 5));
  const SolveResult fd = CoordinateNewton({.sweeps = 10}).solve(ocp);
  const SolveResult exact =
      CoordinateNewton({.sweeps = 10, .derivatives = DerivativeSource::kExact}).solve(ocp);
  EXPECT_LT((fd.u - exact.u).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(exact.hessian_evaluations, 0);
  EXPECT_EQ(fd.hessian_evaluations, 0);
}

TEST(CoordinateNewton, IterationBudgetIsAStatusNotSuccess) {
  std::mt19937 rng(6);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kTorque, Discretisation::kRk4, 5));
  CoordinateNewton solver({.sweeps = 10});
  const SolveResult result = solver.solve(ocp, std::nullopt, {.max_iterations = 2});
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(result.iterations, 2);
  EXPECT_EQ(result.max_bound_violation, 0.0);
}

TEST(CoordinateNewton, StepToleranceStopsEarly) {
  std::mt19937 rng(8);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kVelocity, Discretisation::kHeun, 3));
  CoordinateNewton solver({.sweeps = 500, .step_tolerance = 1e-9});
  const SolveResult result = solver.solve(ocp);
  EXPECT_EQ(result.status, SolveStatus::kConverged);
  EXPECT_LT(result.iterations, 500);
}

TEST(CoordinateNewton, WarmStartIsUsedOnlyWhenAskedFor) {
  std::mt19937 rng(9);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kVelocity, Discretisation::kHeun, 5));
  const Eigen::VectorXd guess = ocp.project(Eigen::VectorXd::Constant(10, 0.7));
  const SolveResult cold = CoordinateNewton({.sweeps = 1}).solve(ocp, guess);
  const SolveResult warm =
      CoordinateNewton({.sweeps = 1, .initial_guess = InitialGuess::kWarmStart}).solve(ocp, guess);
  EXPECT_EQ(cold.initial_guess, InitialGuess::kZeros);
  EXPECT_EQ(warm.initial_guess, InitialGuess::kWarmStart);
  EXPECT_NE(cold.u, warm.u);
}

TEST(Solver, RejectsAnInitialGuessOfTheWrongSize) {
  OcpDefinition d;
  d.reference = Eigen::VectorXd::Constant(5, 50.0);
  const Ocp ocp(d);
  const SolveResult result = CoordinateNewton({}).solve(ocp, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(result.status, SolveStatus::kInvalidInput);
  EXPECT_NE(result.message.find("10 finite values"), std::string::npos);
}

}  // namespace
}  // namespace hst
