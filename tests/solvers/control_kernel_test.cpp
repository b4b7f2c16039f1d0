// The control kernel does a whole NMPC step: each step's problem is the
// estimate, the held input, the pump speed and the reference window; the
// start is the previous solution shifted as configured; a solve without a
// usable point holds the last input; a non-finite estimate solves nothing.
// The real-time solvers inside it answer as Solver::solve's kernels do.
#include "solvers/control_kernel.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <vector>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"
#include "solvers/realtime_solvers.hpp"

namespace hst {
namespace {

// Records what it was asked and answers a fixed point, or a NaN one.
class SpySolver final : public StepSolver<double> {
 public:
  void solve(const Ocp& ocp, const Eigen::VectorXd* warm, SolveResult& result) override {
    problems.push_back(ocp.definition());
    starts.push_back(warm ? std::optional<Eigen::VectorXd>(*warm) : std::nullopt);
    result.u = Eigen::VectorXd::LinSpaced(ocp.num_variables(), 0.5, 0.9) * (1.0 + 0.01 * calls);
    if (answer_nan) result.u[0] = std::nan("");
    result.cost = 1.0;
    ++calls;
  }
  std::vector<OcpDefinition> problems;
  std::vector<std::optional<Eigen::VectorXd>> starts;
  bool answer_nan = false;
  int calls = 0;
};

constexpr int kN = 4;
constexpr double kTs = 0.05;

OcpDefinition definition() {
  return testing_support::paper_definition(Objective::kVelocity, Discretisation::kHeun, kN);
}

ExtendedState<double> start_estimate() {
  return (ExtendedState<double>() << 0.9, 0.5, 4e6, 100.0, 4e-6, 7.0).finished();
}

Ukf estimator() { return Ukf(rostock_like(), UkfOptions{}, kTs, start_estimate()); }

TEST(ControlKernel, EachStepsProblemIsTheEstimateTheHeldInputAndTheWindow) {
  SpySolver spy;
  ControlKernel<double> kernel(definition(), estimator(), WarmStart{}, spy);
  const double window[kN] = {100.0, 101.0, 102.0, 103.0};
  ASSERT_TRUE(kernel.step(nullptr, 73.0, window));
  const OcpDefinition first = spy.problems.at(0);  // a copy: the spy's vector grows
  EXPECT_EQ(first.x0, start_estimate().head<4>());
  EXPECT_EQ(first.exogenous.omega_P, 73.0);
  EXPECT_EQ(first.exogenous.q_U, 4e-6);
  EXPECT_EQ(first.exogenous.tau_U, 7.0);
  EXPECT_EQ(first.previous_input, Input<double>(1.0, 0.0));
  EXPECT_EQ(first.reference, Eigen::Map<const Eigen::VectorXd>(window, kN));

  const Eigen::VectorXd answered = kernel.solved().u;
  EXPECT_EQ(kernel.input(), Input<double>(answered[0], answered[kN]));
  const Eigen::Vector2d y(4.1e6, 99.0);
  ASSERT_TRUE(kernel.step(&y, 74.0, window));
  const OcpDefinition& second = spy.problems.at(1);
  EXPECT_NE(second.x0, first.x0);  // corrected by y
  EXPECT_EQ(second.x0, kernel.estimate().head<4>());
  EXPECT_EQ(second.previous_input, Input<double>(answered[0], answered[kN]));
  EXPECT_EQ(second.exogenous.omega_P, 74.0);
}

TEST(ControlKernel, StartsFromThePreviousSolutionAsConfigured) {
  const double window[kN] = {100.0, 100.0, 100.0, 100.0};
  const auto starts_of = [&](WarmStart warm) {
    SpySolver spy;
    ControlKernel<double> kernel(definition(), estimator(), warm, spy);
    std::vector<Eigen::VectorXd> answers;
    for (int k = 0; k < 3; ++k) {
      kernel.step(nullptr, 73.0, window);
      answers.push_back(kernel.solved().u);
    }
    EXPECT_FALSE(spy.starts[0]);  // nothing solved before the first step
    return std::pair(spy.starts, answers);
  };
  const auto [shifted_starts, shifted_answers] = starts_of({.shift = Shift::kDropLast});
  ASSERT_TRUE(shifted_starts[2]);
  EXPECT_EQ(*shifted_starts[2], shifted(shifted_answers[1], Shift::kDropLast));
  const auto [kept_starts, kept_answers] = starts_of({.shifted = false});
  ASSERT_TRUE(kept_starts[1]);
  EXPECT_EQ(*kept_starts[1], kept_answers[0]);
  const auto [cold_starts, cold_answers] = starts_of({.enabled = false});
  EXPECT_FALSE(cold_starts[2]);
}

TEST(ControlKernel, HoldsTheLastInputWhenASolveGivesNoUsablePoint) {
  SpySolver spy;
  ControlKernel<double> kernel(definition(), estimator(), WarmStart{}, spy);
  const double window[kN] = {100.0, 100.0, 100.0, 100.0};
  kernel.step(nullptr, 73.0, window);
  const Input<double> first = kernel.input();
  const Eigen::VectorXd first_answer = kernel.solved().u;
  spy.answer_nan = true;
  kernel.step(nullptr, 73.0, window);
  EXPECT_EQ(kernel.input(), first);
  spy.answer_nan = false;
  kernel.step(nullptr, 73.0, window);
  ASSERT_TRUE(spy.starts[2]);
  EXPECT_EQ(*spy.starts[2], shifted(first_answer));  // the last usable solution, not the NaN one
}

TEST(ControlKernel, SolvesNothingFromANonFiniteEstimate) {
  SpySolver spy;
  ControlKernel<double> kernel(definition(), estimator(), WarmStart{}, spy);
  const double window[kN] = {100.0, 100.0, 100.0, 100.0};
  const Eigen::Vector2d broken(std::nan(""), 100.0);
  EXPECT_FALSE(kernel.step(&broken, 73.0, window));
  EXPECT_EQ(spy.calls, 0);
  EXPECT_EQ(kernel.input(), Input<double>(1.0, 0.0));
}

// The real-time solvers give what the registry's solvers give from the
// same start: the same kernels, without the framework around them.
TEST(RealtimeSolvers, AnswerAsTheRegistrysSolvers) {
  std::mt19937 rng(12);
  const OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kTorque,
                                                                      Discretisation::kHeun, 5);
  const Ocp ocp(d);
  const BasicOcp<float> single(d);
  const Eigen::VectorXd warm = Eigen::VectorXd::Constant(10, 0.6);
  const auto registry_answer = [&](const char* name, const char* options, bool from_warm) {
    return make_solver(name, YAML::Load(options))
        ->solve(ocp, from_warm ? std::optional(warm) : std::nullopt);
  };
  const auto realtime_answer = [&](auto& solver, const auto& problem, bool from_warm) {
    SolveResult result;
    solver.solve(problem, from_warm ? &warm : nullptr, result);
    return result;
  };
  RealtimeProjectedNewton<double> pn(5, ProjectedNewtonOptions{}, 500);
  RealtimeProjectedNewton<float> pn_single(5, ProjectedNewtonOptions{}, 500);
  RealtimeCoordinateNewton<double> cn(5, CoordinateNewtonOptions{});
  for (bool from_warm : {false, true}) {
    SolveResult a = realtime_answer(pn, ocp, from_warm);
    const SolveResult b = registry_answer("projected_newton", "{}", from_warm);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.iterations, b.iterations);
    pn.solve(ocp, from_warm ? &warm : nullptr, a);  // into the same result, as a kernel does
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.cost_evaluations, b.cost_evaluations);
    EXPECT_EQ(a.cost, ocp.cost(a.u));
    const SolveResult c = realtime_answer(cn, ocp, from_warm);
    const SolveResult e =
        registry_answer("coordinate_newton", "{initial_guess: warm_start}", from_warm);
    EXPECT_EQ(c.u, e.u);
    const SolveResult f = realtime_answer(pn_single, single, from_warm);
    const SolveResult g = registry_answer("projected_newton", "{precision: single}", from_warm);
    EXPECT_EQ(f.u, g.u);
  }
}

}  // namespace
}  // namespace hst

namespace hst {
namespace {

// A counter that moves one tick a call: the probe then counts its marks.
std::uint32_t calls = 0;
std::uint32_t one_tick_a_call() { return ++calls; }

// The kernels mark each iteration's start and the last one's end. A sweep
// is a span; in projected_newton every call of the iteration body is one,
// the last that stops in it too (so a solve has at most its cap plus one).
TEST(IterationProbe, MarksEveryIterationOfBothKernels) {
  std::mt19937 rng(13);
  const OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                      Discretisation::kHeun, 5);
  const Ocp ocp(d);
  IterationProbe probe{.now = one_tick_a_call};
  RealtimeProjectedNewton<double> pn(5, ProjectedNewtonOptions{}, 500, {}, &probe);
  RealtimeCoordinateNewton<double> cn(5, CoordinateNewtonOptions{}, &probe);
  SolveResult result;
  cn.solve(ocp, nullptr, result);
  EXPECT_EQ(result.iterations, 10);
  EXPECT_EQ(probe.marks, 11);
  EXPECT_EQ(probe.total, 10u);
  EXPECT_EQ(probe.longest, 1u);
  pn.solve(ocp, nullptr, result);
  ASSERT_GT(result.iterations, 1);
  EXPECT_GE(probe.marks - 1, result.iterations);
  EXPECT_LE(probe.marks - 1, result.iterations + 1);
  EXPECT_EQ(probe.total, static_cast<std::uint32_t>(probe.marks - 1));
}

}  // namespace
}  // namespace hst
