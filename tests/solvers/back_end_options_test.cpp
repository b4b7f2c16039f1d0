// The back ends' option validation (against Ipopt's own registry, NLopt's
// algorithm names) and their status mapping, including budgets.
#include <gtest/gtest.h>

#include "../core/random_instances.hpp"
#include "config_errors.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlopt_solver.hpp"
#include "solvers/projected_newton.hpp"
#include "solvers/registry.hpp"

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
  expect_error("ipopt", "{mu_strategy: fastest}",
               "solver.options.mu_strategy: Ipopt rejected the value for its option 'mu_strategy'");
  expect_error("ipopt", "{tolerance: -1}", "solver.options.tolerance: Ipopt rejected");
  expect_error("ipopt", "{ipopt: {no_such_option: 3}}",
               "solver.options.ipopt.no_such_option: Ipopt has no option 'no_such_option'");
  expect_error("ipopt", "{ipopt: {bound_push: 'far'}}",
               "solver.options.ipopt.bound_push: Ipopt rejected");
  expect_error("ipopt", "{ipopt: {max_iter: 1.5}}",
               "solver.options.ipopt.max_iter: Ipopt rejected");
  expect_error("ipopt", "{ipopt: [1]}", "expected a mapping of Ipopt option");
  expect_error("ipopt", "{tolerence: 1e-8}", "did you mean 'tolerance'");
}

TEST(IpoptOptions, PassThroughOptionsAreApplied) {
  const auto solver = make_solver(
      "ipopt", YAML::Load("{ipopt: {bound_push: 0.001, max_soc: 2, nlp_scaling_method: none}}"));
  const auto& ipopt = dynamic_cast<const IpoptSolver&>(*solver);
  EXPECT_EQ(ipopt.options().passthrough.size(), 3u);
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
  expect_error("projected_newton", "{initial_guess: previous}", "expected zeros or warm_start");
}

Ocp velocity_instance(int seed) {
  std::mt19937 rng(seed);
  return Ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                         Discretisation::kHeun, 5));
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

INSTANTIATE_TEST_SUITE_P(
    Registered, EverySolverBudget,
    testing::Values(BudgetCase{"coordinate_newton", "coordinate_newton", "{sweeps: 10}"},
                    BudgetCase{"projected_newton", "projected_newton", "{}"},
                    BudgetCase{"ipopt", "ipopt", "{}"},
                    BudgetCase{"nlopt_slsqp", "nlopt", "{algorithm: LD_SLSQP}"},
                    BudgetCase{"nlopt_bobyqa", "nlopt", "{algorithm: LN_BOBYQA}"}),
    [](const auto& info) { return std::string(info.param.name); });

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

TEST(Ipopt, WarmStartReusesTheMultipliersOfTheLastSolve) {
  const Ocp ocp = velocity_instance(15);
  const auto solver = make_solver("ipopt", YAML::Load("{warm_start: true}"));
  const SolveResult first = solver->solve(ocp);
  const SolveResult second = solver->solve(ocp, first.u);
  ASSERT_TRUE(is_success(second.status)) << second.message;
  EXPECT_LE(second.iterations, first.iterations);
  EXPECT_NEAR(second.cost, first.cost, 1e-9 * first.cost);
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
  const SolveResult result = ProjectedNewton({}).solve(ocp, Eigen::VectorXd::Constant(10, 0.5));
  EXPECT_TRUE(is_success(result.status)) << result.message;
  EXPECT_GT(result.safeguarded_steps, 0);
  EXPECT_EQ(result.max_bound_violation, 0.0);
  EXPECT_TRUE(result.u.tail(5).isApprox(Eigen::VectorXd::Constant(5, -1.0)));
}

}  // namespace
}  // namespace hst
