// projected_newton on harvested closed-loop steps, warm-started as the loop
// gave them, where it once ran into its 500-iteration limit. Each must now
// converge within a few iterations, at a cost no worse than Ipopt's at tol
// 1e-12, inside the bounds; and on a long horizon where Gauss-Newton alone
// converges linearly. And its two ways of solving the Newton step
// (dense Cholesky, Riccati recursion) on horizons beyond the test set's.
#include <gtest/gtest.h>

#include "../../core/random_instances.hpp"
#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"

namespace hst {
namespace {

OcpInstance data_instance(const std::string& data_file) {
  return load_instance_file(std::string(HST_SOURCE_DIR) + "/tests/solvers/data/" + data_file);
}

void expect_fast_and_optimal(const std::string& data_file, int max_iterations) {
  const OcpInstance instance = data_instance(data_file);
  const Ocp ocp(instance.definition);
  const auto newton = make_solver("projected_newton", YAML::Node());
  const SolveResult r = newton->solve(ocp, instance.initial_guess);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_LE(r.iterations, max_iterations);
  const auto ipopt = make_solver("ipopt", YAML::Load("{tolerance: 1e-12}"));
  const SolveResult reference = ipopt->solve(ocp, instance.initial_guess);
  EXPECT_LE(r.cost, reference.cost * (1.0 + 1e-12));
  EXPECT_EQ(r.max_bound_violation, 0.0);
}

// velocity_constant step 191: u_M,4 sits just inside its upper bound. Before
// the stall rule the method spent 500 iterations there with J already at its
// optimum.
TEST(ProjectedNewton, StopsWhereJNoLongerDecreasesNearABound) {
  expect_fast_and_optimal("near_bound_velocity_step.json", 50);
}

// torque_harmonic step 1147 (step 137 behaved alike): variables next to
// their bounds with Newton steps pointing outward. Clipped by the projection
// every iteration while the other variables moved as if they were free, the
// method crawled to the 500-iteration limit 3e-2 above the optimum, until
// the Newton step was solved over the box (the face's active-set loop).
TEST(ProjectedNewton, TakesNewtonStepsOnTheFaceNextToBounds) {
  expect_fast_and_optimal("bound_crawl_torque_step.json", 30);
}

// torque_constant step 1150 at N = 40 (harvested_N40, benchmarks/problem_sets/):
// the residuals are large at the optimum, and the Gauss-Newton steps contract
// by 0.92 each, on one face with full steps: 95 iterations. The hybrid
// Hessian (the default) takes the exact one once that shows.
TEST(ProjectedNewton, TheHybridHessianEndsGaussNewtonsLinearConvergence) {
  expect_fast_and_optimal("large_residual_torque_N40_step.json", 20);
  const OcpInstance instance = data_instance("large_residual_torque_N40_step.json");
  const SolveResult gauss_newton =
      make_solver("projected_newton", YAML::Load("{hessian: gauss_newton}"))
          ->solve(Ocp(instance.definition), instance.initial_guess);
  EXPECT_EQ(gauss_newton.status, SolveStatus::kConverged) << gauss_newton.message;
  EXPECT_GT(gauss_newton.iterations, 50);
}

// The Riccati step solves the same face problems as the dense one, so both
// converge to the same point; at N = 20 and 40, for both Hessians and
// objectives, with and without the input-rate term (whose stage form
// carries the previous input in the state), from zeros (many bounds to find).
TEST(ProjectedNewton, RiccatiAndDenseStepsAgreeOnLongHorizons) {
  std::mt19937 rng(2026);
  int compared = 0;
  for (const int N : {20, 40}) {
    for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
      for (const bool input_rate : {false, true}) {
        OcpDefinition d =
            testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, N);
        if (input_rate) {
          d.cost.weights.w_du_M = d.cost.weights.w_du_P = d.cost.weights.w1;
          d.previous_input << 0.6, 0.3;
        }
        const Ocp ocp(d);
        for (const char* hessian : {"gauss_newton", "exact"}) {
          const std::string options = std::string("{hessian: ") + hessian + ", step: ";
          const SolveResult dense =
              make_solver("projected_newton", YAML::Load(options + "dense}"))->solve(ocp);
          const SolveResult riccati =
              make_solver("projected_newton", YAML::Load(options + "riccati}"))->solve(ocp);
          const std::string what =
              "N = " + std::to_string(N) + " " + hessian + (input_rate ? " input rate" : "");
          EXPECT_EQ(dense.status, SolveStatus::kConverged) << what << ": " << dense.message;
          EXPECT_EQ(riccati.status, SolveStatus::kConverged) << what << ": " << riccati.message;
          EXPECT_NEAR(riccati.cost, dense.cost, 1e-10 * dense.cost) << what;
          EXPECT_LE((riccati.u - dense.u).cwiseAbs().maxCoeff(), 1e-5) << what;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 16);
}

// The search phase (face steps projected by the search) changes the path,
// not the point: with it always, and never, from zeros (where it runs) and
// from the optimum of the step before (where it seldom does), both steps
// and Hessians converge to the same cost.
TEST(ProjectedNewton, TheSearchPhaseReachesTheSameOptimum) {
  std::mt19937 rng(2027);
  int compared = 0;
  for (const int N : {5, 40}) {
    for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
      const Ocp ocp(
          testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, N));
      for (const char* hessian : {"gauss_newton", "exact"}) {
        const std::string options = std::string("{hessian: ") + hessian + ", search_phase: ";
        const SolveResult always =
            make_solver("projected_newton", YAML::Load(options + "always}"))->solve(ocp);
        const SolveResult never =
            make_solver("projected_newton", YAML::Load(options + "never}"))->solve(ocp);
        const std::string what = "N = " + std::to_string(N) + " " + hessian;
        EXPECT_EQ(always.status, SolveStatus::kConverged) << what << ": " << always.message;
        EXPECT_EQ(never.status, SolveStatus::kConverged) << what << ": " << never.message;
        EXPECT_NEAR(always.cost, never.cost, 1e-10 * never.cost) << what;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 8);
}

}  // namespace
}  // namespace hst
