// projected_newton on harvested closed-loop steps, warm-started as the loop
// gave them, where it once ran into its 500-iteration limit. Each must now
// converge within a few iterations, at a cost no worse than Ipopt's at tol
// 1e-12, inside the bounds.
#include <gtest/gtest.h>

#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"

namespace hst {
namespace {

void expect_fast_and_optimal(const std::string& data_file, int max_iterations) {
  const OcpInstance instance =
      load_instance_file(std::string(HST_SOURCE_DIR) + "/tests/solvers/data/" + data_file);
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

}  // namespace
}  // namespace hst
