// projected_newton on a harvested closed-loop step (velocity_constant, step
// 191, warm start as the loop gave it) where u_M,4 sits just inside its upper
// bound: before the stall rule the method spent 500 iterations there with J
// already at its optimum. It must stop as converged, early, at a cost no
// worse than Ipopt's at tol 1e-12.
#include <gtest/gtest.h>

#include "benchmarks/instance_file.hpp"
#include "solvers/registry.hpp"

namespace hst {
namespace {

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

}  // namespace
}  // namespace hst
