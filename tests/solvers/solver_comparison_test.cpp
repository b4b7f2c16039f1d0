// One test body for every registered solver: on the fixed instance set, the
// cost is within the configuration's documented tolerance of the best
// verified reference (docs/solvers.md, "Accuracy"), the bounds hold to
// 1e-12, and the configurations marked so end with a success status (a
// `converged` claim verified by the framework) on every instance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "instance_set.hpp"
#include "tests/solvers/registry_coverage.hpp"

namespace hst {
namespace {

using testing_support::instance_set;

struct SolverCase {
  const char* name;
  const char* solver;
  const char* options;  // YAML
  bool warm;            // start near the reference solution (see near_start)
  double tolerance;     // worst relative cost gap allowed (documented)
  int max_failures;     // instances without a success status allowed (measured, documented)
};

void PrintTo(const SolverCase& c, std::ostream* out) { *out << c.name; }

// A warm start as a closed loop would give it: within 0.05 of the optimum
// in every input (a fixed draw), projected onto the bounds.
Eigen::VectorXd near_start(const Ocp& ocp, const Eigen::VectorXd& optimum) {
  std::mt19937 rng(static_cast<unsigned>(optimum.size()));
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  Eigen::VectorXd u = optimum;
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] += offset(rng);
  return ocp.project(u);
}

class EverySolver : public testing::TestWithParam<SolverCase> {};

// The reference a solver is held to, never built from its own results: the
// best known solution for every back end but the two that search builds it
// from, which meet the other's multi-start instead.
double reference_for(const std::string& solver, std::size_t instance) {
  if (solver == "projected_newton") return testing_support::ipopt_only_costs()[instance];
  if (solver == "ipopt") return testing_support::newton_only_costs()[instance];
  return instance_set()[instance].reference.cost;
}

TEST_P(EverySolver, MatchesAnIndependentReferenceWithinItsTolerance) {
  const SolverCase& c = GetParam();
  const auto solver = make_solver(c.solver, YAML::Load(c.options));
  const auto local_solver = make_solver("projected_newton", YAML::Node());
  double worst = 0.0;
  int failures = 0, checked = 0;
  for (std::size_t index = 0; index < instance_set().size(); ++index) {
    const auto& instance = instance_set()[index];
    const Ocp& ocp = *instance.ocp;
    const double reference = reference_for(c.solver, index);
    ASSERT_TRUE(std::isfinite(reference)) << instance.name << ": no verified reference";
    ++checked;
    const std::optional<Eigen::VectorXd> start =
        c.warm ? std::optional(near_start(ocp, instance.reference.u)) : std::nullopt;
    const SolveResult result = solver->solve(ocp, start);
    const double gap = (result.cost - reference) / std::abs(reference);
    worst = std::max(worst, gap);
    failures += !is_success(result.status);
    EXPECT_LE(result.max_bound_violation, 1e-12) << instance.name;
    EXPECT_LE(gap, c.tolerance) << instance.name << ": " << result.message;
    if (result.status == SolveStatus::kConverged && gap > 1e-8) {
      // A verified claim above the reference must be a local minimum: a
      // local solve from it finds nothing lower.
      const SolveResult local = local_solver->solve(ocp, result.u);
      EXPECT_GE(local.cost, result.cost * (1.0 - 1e-8))
          << instance.name << ": verified at " << gap << " above the reference, but a local "
          << "solve lowers J to " << local.cost << " from " << result.cost;
    }
  }
  EXPECT_LE(failures, c.max_failures);
  EXPECT_EQ(checked, static_cast<int>(instance_set().size()));
  RecordProperty("worst_relative_gap", std::to_string(worst));
  std::cout << c.name << ": worst relative gap " << worst << ", " << failures << " unsuccessful of "
            << instance_set().size() << "\n";
}

// Tolerances: the worst gap measured on this set, rounded up by about an
// order of magnitude; failures: the instances without a verified success,
// as measured (with a margin of four for the methods that stop at maxeval,
// whose outcome moves with the start) (docs/solvers.md, "Accuracy").
const SolverCase kSolverCases[] = {
    SolverCase{"ipopt_cold", "ipopt", "{}", false, 1e-8, 1},
    SolverCase{"ipopt_warm", "ipopt", "{}", true, 1e-9, 0},
    SolverCase{"projected_newton_cold", "projected_newton", "{}", false, 1e-9, 0},
    SolverCase{"projected_newton_warm", "projected_newton", "{}", true, 1e-9, 0},
    SolverCase{"projected_newton_exact_cold", "projected_newton", "{hessian: exact}", false, 1e-9,
               0},
    SolverCase{"projected_newton_exact_warm", "projected_newton", "{hessian: exact}", true, 1e-9,
               0},
    SolverCase{"projected_newton_riccati_cold", "projected_newton", "{step: riccati}", false, 1e-9,
               0},
    SolverCase{"projected_newton_riccati_warm", "projected_newton", "{step: riccati}", true, 1e-9,
               0},
    SolverCase{"projected_newton_riccati_exact_cold", "projected_newton",
               "{step: riccati, hessian: exact}", false, 1e-9, 0},
    // Ceres projects its trust-region step onto the box, so wherever a
    // bound is active its radius collapses: only the interior instances succeed.
    SolverCase{"ceres_levenberg_marquardt_cold", "ceres", "{}", false, 2.0, 59},
    SolverCase{"ceres_levenberg_marquardt_warm", "ceres", "{}", true, 0.5, 59},
    SolverCase{"ceres_dogleg_warm", "ceres", "{trust_region_strategy: dogleg}", true, 50.0, 59},
    SolverCase{"coordinate_newton_paper_cold", "coordinate_newton", "{sweeps: 10}", false, 5e4, 0},
    SolverCase{"coordinate_newton_paper_warm", "coordinate_newton",
               "{sweeps: 10, initial_guess: warm_start}", true, 3e3, 0},
    SolverCase{"nlopt_tnewton_cold", "nlopt", "{algorithm: LD_TNEWTON_PRECOND_RESTART}", false, 0.1,
               5},
    SolverCase{"nlopt_slsqp_cold", "nlopt", "{algorithm: LD_SLSQP}", false, 1e-6, 4},
    SolverCase{"nlopt_slsqp_warm", "nlopt", "{algorithm: LD_SLSQP}", true, 1e-9, 0},
    SolverCase{"nlopt_lbfgs_cold", "nlopt", "{algorithm: LD_LBFGS}", false, 0.2, 13},
    SolverCase{"nlopt_lbfgs_warm", "nlopt", "{algorithm: LD_LBFGS}", true, 2e-5, 6},
    SolverCase{"nlopt_mma_warm", "nlopt", "{algorithm: LD_MMA}", true, 1.0, 51},
    SolverCase{"nlopt_ccsaq_warm", "nlopt", "{algorithm: LD_CCSAQ}", true, 1.0, 51},
    SolverCase{"nlopt_bobyqa_warm", "nlopt", "{algorithm: LN_BOBYQA}", true, 10.0, 48},
    SolverCase{"nlopt_cobyla_warm", "nlopt", "{algorithm: LN_COBYLA}", true, 600.0, 67},
    SolverCase{"nlopt_sbplx_warm", "nlopt", "{algorithm: LN_SBPLX}", true, 100.0, 62}};

INSTANTIATE_TEST_SUITE_P(Registered, EverySolver, testing::ValuesIn(kSolverCases),
                         [](const auto& info) { return std::string(info.param.name); });

// A new back end cannot miss the shared test body: every registered solver
// has at least one case above.
TEST(EverySolver, CoversEveryRegisteredSolver) {
  testing_support::expect_every_registered_solver_in(kSolverCases);
}

// The agreement the shared body relies on, stated on its own: Ipopt's and
// projected_newton's multi-starts reach the same optimum on every instance,
// and the best known solution is the lower of them.
TEST(InstanceSet, IpoptAndProjectedNewtonReachTheSameOptimaAlone) {
  int compared = 0;
  for (std::size_t index = 0; index < instance_set().size(); ++index) {
    const auto& instance = instance_set()[index];
    const double a = testing_support::ipopt_only_costs()[index];
    const double b = testing_support::newton_only_costs()[index];
    ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << instance.name;
    EXPECT_LE(std::abs(a - b) / std::abs(instance.reference.cost), 1e-9) << instance.name;
    EXPECT_LE(instance.reference.cost, std::min(a, b) * (1.0 + 1e-9)) << instance.name;
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(instance_set().size()));
}

TEST(InstanceSet, CoversTheIssueMatrix) {
  const auto& set = instance_set();
  EXPECT_GE(set.size(), 50u);
  int interior = 0, bound_active = 0;
  std::set<int> horizons;
  std::set<Objective> objectives;
  std::set<Discretisation> discretisations;
  for (const auto& instance : set) {
    ASSERT_TRUE(is_success(instance.reference.status)) << instance.name;
    (instance.active_bounds == 0 ? interior : bound_active)++;
    horizons.insert(instance.ocp->horizon());
    objectives.insert(instance.ocp->definition().cost.objective);
    discretisations.insert(instance.ocp->definition().discretisation);
  }
  EXPECT_GE(interior, 6);
  EXPECT_GE(bound_active, 50);
  EXPECT_TRUE(horizons.count(3) && horizons.count(5) && horizons.count(10));
  EXPECT_EQ(objectives.size(), 2u);
  EXPECT_EQ(discretisations.size(), 3u);
}

// projected_newton claims convergence where its Newton model predicts no
// decrease beyond 1e-12 |J|, or where the framework's check finds none: its
// points pass that check by three orders, although the absolute projected
// gradient there ranges from 1e-5 to about 4 (it is not scale-invariant:
// with the paper's weights J reaches 1e7 and its Hessian 1e13).
TEST(ProjectedNewton, ClaimsConvergenceOnlyWhereNoStepLowersJ) {
  const auto solver = make_solver("projected_newton", YAML::Node());
  for (const auto& instance : instance_set()) {
    const SolveResult result = solver->solve(*instance.ocp);
    ASSERT_EQ(result.status, SolveStatus::kConverged) << instance.name << ": " << result.message;
    EXPECT_LE(result.verified_decrease, 1e-12) << instance.name << ": " << result.message;
  }
}

}  // namespace
}  // namespace hst
