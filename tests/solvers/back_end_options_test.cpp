// The back ends' option validation (against Ipopt's own registry, NLopt's
// algorithm names) and their status mapping, including budgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "../core/random_instances.hpp"
#include "config_errors.hpp"
#include "solvers/ceres_solver.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlopt_solver.hpp"
#include "solvers/projected_newton/projected_newton.hpp"
#include "tests/solvers/registry_coverage.hpp"

namespace hst {
namespace {

using testing_support::solver_error;

void expect_error(const std::string& name, const std::string& options, const std::string& part) {
  const std::string message = solver_error(name, options);
  EXPECT_NE(message.find(part), std::string::npos) << name << " " << options << ": " << message;
}

TEST(IpoptOptions, AreValidatedAgainstIpopt) {
  expect_error("ipopt", "{tolerance: tight}", "solver.options.tolerance");
  expect_error("ipopt", "{max_iterations: 2.5}", "expected an integer");
  expect_error("ipopt", "{hessian: bfgs}", "expected exact or limited-memory");
  expect_error(
      "ipopt", "{mu_strategy: fastest}",
      "solver.options.mu_strategy (line 1): Ipopt rejected the value for its option 'mu_strategy'");
  expect_error("ipopt", "{tolerance: -1}", "solver.options.tolerance (line 1): must be positive");
  expect_error(
      "ipopt", "{ipopt: {no_such_option: 3}}",
      "solver.options.ipopt.no_such_option (line 1): Ipopt has no option 'no_such_option'");
  expect_error("ipopt", "{ipopt: {bound_push: 'far'}}",
               "solver.options.ipopt.bound_push (line 1): Ipopt rejected");
  expect_error("ipopt", "{ipopt: {max_iter: 1.5}}",
               "solver.options.ipopt.max_iter (line 1): Ipopt rejected");
  expect_error("ipopt", "{ipopt: [1]}",
               "solver.options.ipopt (line 1): expected a mapping of option: value");
  expect_error("ipopt", "{tolerence: 1e-8}", "did you mean 'tolerance'");
  // A nested option is reported at its own line.
  expect_error("ipopt", "tolerance: 1e-8\nipopt:\n  bound_push: far\n",
               "solver.options.ipopt.bound_push (line 3): Ipopt rejected");
}

TEST(NloptOptions, AlgorithmsAreCheckedByName) {
  expect_error("nlopt", "{algorithm: LD_SLSQPP}", "did you mean 'LD_SLSQP'");
  expect_error("nlopt", "{algorithm: LD_AUGLAG}", "needs a subsidiary optimiser");
  expect_error("nlopt", "{algorithm: G_MLSL}", "needs a subsidiary optimiser");
  expect_error("nlopt", "{maxeval: 0}", "solver.options.maxeval");
  expect_error("nlopt", "{xtol_rel: -1}", "must not be negative");
  expect_error("nlopt", "{scale_objective: maybe}", "expected true or false");
  for (const char* algorithm :
       {"LD_SLSQP", "LD_LBFGS", "LD_MMA", "LD_CCSAQ", "LD_TNEWTON_PRECOND_RESTART", "LN_BOBYQA",
        "LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD", "GN_DIRECT_L"}) {
    EXPECT_NO_THROW(make_solver("nlopt", YAML::Load(std::string("{algorithm: ") + algorithm + "}")))
        << algorithm;
  }
}

TEST(ProjectedNewtonOptions, AreValidated) {
  expect_error("projected_newton", "{tolerance: 0}", "must be positive");
  expect_error("projected_newton", "{armijo: 0.7}", "must lie in (0, 0.5)");
  expect_error("projected_newton", "{backtracking: 1}", "must lie in (0, 1)");
  expect_error("projected_newton", "{initial_guess: shifted}",
               "expected zeros, warm_start or previous");
  expect_error("projected_newton", "{hessian: bfgs}", "expected hybrid, gauss_newton or exact");
  expect_error("projected_newton", "{step: sparse}", "expected auto, dense or riccati");
  expect_error("projected_newton", "{search_phase: sometimes}", "expected auto, always or never");
}

TEST(CeresOptions, AreValidated) {
  expect_error("ceres", "{trust_region_strategy: line_search}",
               "expected levenberg_marquardt or dogleg");
  expect_error("ceres", "{dogleg_type: double}", "expected traditional or subspace");
  expect_error("ceres", "{linear_solver: sparse_schur}",
               "expected dense_qr or dense_normal_cholesky");
  expect_error("ceres", "{max_num_iterations: 0}", "solver.options.max_num_iterations");
  expect_error("ceres", "{gradient_tolerance: -1}", "must be finite and not negative");
  expect_error("ceres", "{initial_trust_region_radius: 0}", "must be positive and finite");
  expect_error("ceres", "{max_iterations: 5}", "did you mean 'max_num_iterations'");
  for (const char* options : {"{}", "{trust_region_strategy: dogleg}",
                              "{trust_region_strategy: dogleg, dogleg_type: subspace}",
                              "{linear_solver: dense_normal_cholesky}"}) {
    EXPECT_NO_THROW(make_solver("ceres", YAML::Load(options))) << options;
  }
}

Ocp velocity_instance(int seed) {
  std::mt19937 rng(seed);
  return Ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                         Discretisation::kHeun, 5));
}

TEST(IpoptOptions, PassThroughOptionsReachIpopt) {
  const Ocp ocp = velocity_instance(10);
  const SolveResult exact = make_solver("ipopt", YAML::Node())->solve(ocp);
  // Ipopt's own name for the Hessian option, handed through: Ipopt then
  // never asks for the exact Hessian.
  const SolveResult quasi_newton =
      make_solver("ipopt", YAML::Load("{ipopt: {hessian_approximation: limited-memory}}"))
          ->solve(ocp);
  ASSERT_TRUE(is_success(exact.status) && is_success(quasi_newton.status));
  EXPECT_GT(exact.hessian_evaluations, 0);
  EXPECT_EQ(quasi_newton.hessian_evaluations, 0);
}

// Ceres' NO_CONVERGENCE is either limit; its own iteration limit is the
// iteration-limit status, with Ceres' words kept.
TEST(Ceres, OwnIterationLimitMapsToTheIterationLimitStatus) {
  const Ocp ocp = velocity_instance(13);
  const SolveResult result =
      make_solver("ceres", YAML::Load("{max_num_iterations: 1}"))->solve(ocp);
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit) << result.message;
  EXPECT_NE(result.message.find("NO_CONVERGENCE"), std::string::npos) << result.message;
  EXPECT_LE(result.iterations, 1);
}

// Both least-squares methods refuse a J that is not a sum of squares.
TEST(LeastSquares, NegativeWeightsAreASolverErrorThatSaysWhy) {
  OcpDefinition d;
  d.reference = Eigen::VectorXd::Constant(5, 50.0);
  d.cost.weights.w3 = -1.0;
  const Ocp ocp(d);
  for (const auto& [solver, options] :
       {std::pair{"ceres", "{}"}, std::pair{"projected_newton", "{hessian: gauss_newton}"}}) {
    const SolveResult r = make_solver(solver, YAML::Load(options))->solve(ocp);
    EXPECT_EQ(r.status, SolveStatus::kSolverError) << solver;
    EXPECT_NE(r.message.find("negative"), std::string::npos) << solver << ": " << r.message;
  }
}

struct BudgetCase {
  const char* name;
  const char* solver;
  const char* options;
};

void PrintTo(const BudgetCase& c, std::ostream* out) { *out << c.name; }

class EverySolverBudget : public testing::TestWithParam<BudgetCase> {};

TEST_P(EverySolverBudget, OneIterationIsTheIterationLimitStatusNotSuccess) {
  const Ocp ocp = velocity_instance(11);
  const auto solver = make_solver(GetParam().solver, YAML::Load(GetParam().options));
  const SolveResult result = solver->solve(ocp, std::nullopt, {.max_iterations = 1});
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit) << result.message;
  ASSERT_EQ(result.u.size(), 10);
  EXPECT_TRUE(std::isfinite(result.cost));
  EXPECT_LE(result.max_bound_violation, 1e-12);
}

TEST_P(EverySolverBudget, ExhaustedTimeIsTheTimeLimitStatus) {
  const Ocp ocp = velocity_instance(12);
  const auto solver = make_solver(GetParam().solver, YAML::Load(GetParam().options));
  const SolveResult result = solver->solve(ocp, std::nullopt, {.max_wall_time_s = 1e-9});
  // coordinate_newton checks the clock after each sweep, so one sweep is done.
  EXPECT_EQ(result.status, SolveStatus::kTimeLimit) << result.message;
  ASSERT_EQ(result.u.size(), 10);
  EXPECT_LE(result.max_bound_violation, 1e-12);
}

const BudgetCase kBudgetCases[] = {
    {"coordinate_newton", "coordinate_newton", "{sweeps: 10}"},
    {"projected_newton", "projected_newton", "{}"},
    {"ipopt", "ipopt", "{}"},
    {"nlopt_slsqp", "nlopt", "{algorithm: LD_SLSQP}"},
    {"nlopt_bobyqa", "nlopt", "{algorithm: LN_BOBYQA}"},
    {"projected_newton_exact", "projected_newton", "{hessian: exact}"},
    {"projected_newton_riccati", "projected_newton", "{step: riccati}"},
    {"ceres_levenberg_marquardt", "ceres", "{}"},
    {"ceres_dogleg", "ceres", "{trust_region_strategy: dogleg}"}};

INSTANTIATE_TEST_SUITE_P(Registered, EverySolverBudget, testing::ValuesIn(kBudgetCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(EverySolverBudget, CoversEveryRegisteredSolver) {
  testing_support::expect_every_registered_solver_in(kBudgetCases);
}

TEST(Ipopt, OwnIterationLimitMapsToTheIterationLimitStatus) {
  const Ocp ocp = velocity_instance(13);
  const SolveResult result = make_solver("ipopt", YAML::Load("{max_iterations: 1}"))->solve(ocp);
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(result.native_status, -1);  // Maximum_Iterations_Exceeded
  EXPECT_EQ(result.message, "Maximum_Iterations_Exceeded");
}

TEST(Ipopt, ReportsSetupTimeAndEvaluations) {
  const Ocp ocp = velocity_instance(14);
  const SolveResult result = make_solver("ipopt", YAML::Node())->solve(ocp);
  ASSERT_EQ(result.status, SolveStatus::kConverged) << result.message;
  EXPECT_GT(result.setup_time_s, 0.0);
  EXPECT_LT(result.setup_time_s, result.solve_time_s);
  EXPECT_GT(result.hessian_evaluations, 0);
  EXPECT_GT(result.iterations, 0);
}

// The next sampling step's problem from the last one's solution: with the
// last solve's bound multipliers (warm_start_init_point) Ipopt takes another
// path than from its default multipliers, to the same cost. It is not a
// shorter one here: with Ipopt's default mu_init and bound_push the reused
// multipliers cost 0 to 4 more iterations on these instances
// (docs/solvers.md), so the test checks that they reach Ipopt, not a gain.
TEST(Ipopt, ReuseMultipliersStartsTheNextSolveFromTheLastMultipliers) {
  int differs = 0;
  const int instances = 6;
  for (int seed = 20; seed < 20 + instances; ++seed) {
    std::mt19937 rng(seed);
    OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                  Discretisation::kHeun, 5);
    const Ocp now(d);
    d.reference.array() += 0.5;  // the reference has moved on a little
    const Ocp next(d);
    std::array<SolveResult, 2> second;
    for (const bool reuse : {false, true}) {
      const auto solver = make_solver("ipopt", YAML::Load(std::string("{reuse_multipliers: ") +
                                                          (reuse ? "true" : "false") + "}"));
      const SolveResult first = solver->solve(now);
      ASSERT_TRUE(is_success(first.status)) << first.message;
      second[reuse] = solver->solve(next, first.u);
      ASSERT_TRUE(is_success(second[reuse].status)) << second[reuse].message;
    }
    EXPECT_NEAR(second[1].cost, second[0].cost, 1e-8 * second[0].cost) << "seed " << seed;
    differs += second[1].iterations != second[0].iterations;
  }
  EXPECT_GE(differs, instances / 2);
}

TEST(Nlopt, OwnEvaluationLimitMapsToTheIterationLimitStatus) {
  const Ocp ocp = velocity_instance(16);
  const SolveResult result =
      make_solver("nlopt", YAML::Load("{algorithm: LD_MMA, maxeval: 3}"))->solve(ocp);
  EXPECT_EQ(result.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(result.message, "NLOPT_MAXEVAL_REACHED");
  EXPECT_EQ(result.cost_evaluations, 3);
}

TEST(ProjectedNewton, ModifiedCholeskyHandlesNegativeCurvature) {
  // Only the pump term, with a negative weight: J is strictly concave in u_P.
  OcpDefinition d;
  d.reference = Eigen::VectorXd::Constant(5, 50.0);
  d.x0 << 1.0, 0.0, 1e6, 50.0;
  d.exogenous.omega_P = 73.3;
  d.cost.weights = {.w1 = 0.0, .w2 = 0.0, .w3 = 1e3, .w4 = -1e4, .p = 0.6};
  const Ocp ocp(d);
  // hybrid, the default, starts with the exact Hessian where J is no sum
  // of squares (gauss_newton refuses it: LeastSquares.NegativeWeights...).
  for (const NewtonHessian hessian : {NewtonHessian::kExact, NewtonHessian::kHybrid}) {
    for (const NewtonStep step : {NewtonStep::kDense, NewtonStep::kRiccati}) {
      const SolveResult result = ProjectedNewton({.hessian = hessian, .step = step})
                                     .solve(ocp, Eigen::VectorXd::Constant(10, 0.5));
      EXPECT_TRUE(is_success(result.status)) << result.message;
      EXPECT_GT(result.safeguarded_steps, 0);
      EXPECT_EQ(result.max_bound_violation, 0.0);
      EXPECT_TRUE(result.u.tail(5).isApprox(Eigen::VectorXd::Constant(5, -1.0)));
    }
  }
}

}  // namespace
}  // namespace hst
