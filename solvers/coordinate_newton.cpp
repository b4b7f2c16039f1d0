#include "solvers/coordinate_newton.hpp"

#include "core/config_error.hpp"

namespace hst {

void CoordinateNewtonOptions::validate() const {
  if (sweeps < 1) throw ConfigError("sweeps", "must be at least 1");
  if (!(perturbation > 0.0)) throw ConfigError("perturbation", "must be positive");
  if (!(step_tolerance >= 0.0)) throw ConfigError("step_tolerance", "must not be negative");
}

CoordinateNewton::CoordinateNewton(const CoordinateNewtonOptions& options)
    : Solver("coordinate_newton", options.initial_guess, options.sweeps, ZeroStart::kLiteral),
      options_(options) {
  options_.validate();
}

void CoordinateNewton::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  Eigen::VectorXd& u = result.u;
  u = request.initial;
  CoordinateSweep sweep(ocp, options_.derivatives, options_.perturbation, u);
  result.status =
      request.clamped_by_budget ? SolveStatus::kIterationLimit : SolveStatus::kCompleted;
  const auto past_deadline = [&] { return request.past_deadline(); };
  for (int i = 0; i < request.max_iterations; ++i) {
    const double largest_move = sweep.run(past_deadline);
    ++result.iterations;
    if (sweep.stopped()) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
    if (options_.step_tolerance > 0.0 && largest_move <= options_.step_tolerance) {
      result.status = SolveStatus::kConverged;
      break;
    }
    if (i + 1 < request.max_iterations && request.past_deadline()) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
  }
  const SweepCounts& counts = sweep.counts();
  result.cost_evaluations = counts.cost_evaluations;
  result.gradient_evaluations = counts.gradient_evaluations;
  result.hessian_evaluations = counts.hessian_evaluations;
  result.safeguarded_steps = counts.safeguarded_steps;
  result.message = std::string(to_string(result.status)) + " after " +
                   std::to_string(result.iterations) + " sweeps";
}

}  // namespace hst
