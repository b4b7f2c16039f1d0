// projected_newton on harvested closed-loop steps, warm-started as the loop
// gave them, where it once ran into its 500-iteration limit.
#include <gtest/gtest.h>

#include "benchmarks/instance_file.hpp"
#include "solvers/registry.hpp"

namespace hst {
namespace {

// velocity_constant step 191: u_M,4 sits just inside its upper bound. Before
// the stall rule the method spent 500 iterations there with J already at its
// optimum. It must stop as converged, early, at a cost no worse than Ipopt's
// at tol 1e-12.
TEST(ProjectedNewton, StopsWhereJNoLongerDecreasesNearABound) {
  const OcpInstance instance = load_instance_file(
      std::string(HST_SOURCE_DIR) + "/tests/solvers/data/near_bound_velocity_step.json");
  const Ocp ocp(instance.definition);
  const auto newton = make_solver("projected_newton", YAML::Node());
  const SolveResult r = newton->solve(ocp, instance.initial_guess);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_LT(r.iterations, 50);
  const auto ipopt = make_solver("ipopt", YAML::Load("{tolerance: 1e-12}"));
  const SolveResult reference = ipopt->solve(ocp, instance.initial_guess);
  EXPECT_LE(r.cost, reference.cost * (1.0 + 1e-12));
  EXPECT_EQ(r.max_bound_violation, 0.0);
}

// torque_harmonic step 1147 (step 137 behaved alike): variables next to
// their bounds with Newton steps pointing outward. Clipped by the projection
// every iteration while the other variables moved as if they were free, the
// method crawled to the 500-iteration limit 3e-2 above the optimum. Solving
// the Newton step over the box (the face's active-set loop) must converge in
// a few iterations, to Ipopt's cost or below.
TEST(ProjectedNewton, TakesNewtonStepsOnTheFaceNextToBounds) {
  const OcpInstance instance = load_instance_file(
      std::string(HST_SOURCE_DIR) + "/tests/solvers/data/bound_crawl_torque_step.json");
  const Ocp ocp(instance.definition);
  const auto newton = make_solver("projected_newton", YAML::Node());
  const SolveResult r = newton->solve(ocp, instance.initial_guess);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_LE(r.iterations, 30);
  const auto ipopt = make_solver("ipopt", YAML::Load("{tolerance: 1e-12}"));
  const SolveResult reference = ipopt->solve(ocp, instance.initial_guess);
  EXPECT_LE(r.cost, reference.cost * (1.0 + 1e-12));
  EXPECT_EQ(r.max_bound_violation, 0.0);
}

}  // namespace
}  // namespace hst
