#include "solvers/coordinate_newton.hpp"

#include <algorithm>
#include <chrono>

namespace hst {

CoordinateNewton::CoordinateNewton(CoordinateNewtonOptions options)
    : Solver("coordinate_newton"), options_(options) {}

void CoordinateNewton::do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start,
                                const SolveBudget& budget, SolveResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const int n = ocp.num_variables();
  const bool warm = options_.initial_guess == InitialGuess::kWarmStart && warm_start != nullptr;
  Eigen::VectorXd& u = result.u;
  u = warm ? ocp.project(*warm_start) : Eigen::VectorXd::Zero(n);
  result.initial_guess = warm ? "warm_start" : "zeros";

  CoordinateSweep sweep(ocp, options_.derivatives, options_.perturbation, u);
  const int sweeps = std::min(options_.sweeps, budget.max_iterations);
  result.status = SolveStatus::kCompleted;
  for (int i = 0; i < sweeps; ++i) {
    const double largest_move = sweep.run();
    ++result.iterations;
    if (options_.step_tolerance > 0.0 && largest_move <= options_.step_tolerance) {
      result.status = SolveStatus::kConverged;
      break;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > budget.max_wall_time_s && i + 1 < options_.sweeps) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
  }
  const SweepCounts& counts = sweep.counts();
  result.cost_evaluations = counts.cost_evaluations;
  result.gradient_evaluations = counts.gradient_evaluations;
  result.hessian_evaluations = counts.hessian_evaluations;
  result.safeguarded_steps = counts.safeguarded_steps;
  if (result.status == SolveStatus::kCompleted && sweeps < options_.sweeps) {
    result.status = SolveStatus::kIterationLimit;
  }
  result.message = std::string(to_string(result.status)) + " after " +
                   std::to_string(result.iterations) + " sweeps";
}

std::unique_ptr<Solver> make_coordinate_newton(YamlMap& options) {
  CoordinateNewtonOptions o;
  o.sweeps = options.get_int("sweeps", o.sweeps);
  if (o.sweeps < 1) options.fail("sweeps", "must be at least 1");
  o.perturbation = options.get_double("perturbation", o.perturbation);
  if (o.perturbation <= 0.0) options.fail("perturbation", "must be positive");
  o.derivatives = options.get_enum("derivatives", kDerivativeSourceNames, o.derivatives);
  o.initial_guess = options.get_enum("initial_guess", kInitialGuessNames, o.initial_guess);
  o.step_tolerance = options.get_double("step_tolerance", o.step_tolerance);
  if (o.step_tolerance < 0.0) options.fail("step_tolerance", "must not be negative");
  return std::make_unique<CoordinateNewton>(o);
}

}  // namespace hst
