#include "solvers/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>

#include "solvers/convergence_check.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst {
namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

double SolveRequest::remaining_s() const {
  if (!has_deadline()) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(deadline - Clock::now()).count();
}

SolveResult Solver::solve(const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm_start,
                          const SolveBudget& budget) {
  SolveResult result;
  result.solver = name_;
  const int n = ocp.num_variables();
  if (warm_start && (warm_start->size() != n || !warm_start->allFinite())) {
    result.status = SolveStatus::kInvalidInput;
    result.message = "initial guess must have " + std::to_string(n) + " finite values";
    return result;
  }
  if (!(budget.max_wall_time_s > 0.0) || budget.max_iterations < 1) {
    result.status = SolveStatus::kInvalidInput;
    result.message = "budget must allow positive time and at least one iteration";
    return result;
  }

  SolveRequest request;
  request.started = SolveRequest::Clock::now();
  const double cpu_started = thread_cpu_seconds();
  if (std::isfinite(budget.max_wall_time_s)) {
    request.deadline = request.started + std::chrono::duration_cast<SolveRequest::Clock::duration>(
                                             std::chrono::duration<double>(budget.max_wall_time_s));
  }
  request.max_iterations = std::min(max_iterations_, budget.max_iterations);
  request.clamped_by_budget = budget.max_iterations < max_iterations_;
  const bool warm = initial_guess_ != InitialGuess::kZeros && warm_start.has_value();
  request.start = warm ? initial_guess_ : InitialGuess::kZeros;
  request.initial = start_point(ocp, warm ? &*warm_start : nullptr, zero_start_);
  result.initial_guess = request.start;
  // A back end's own failure is a status; a logic_error or bad_alloc is a
  // bug (or the machine's), and goes on to the program's exit code 4.
  try {
    do_solve(ocp, request, result);
  } catch (const std::runtime_error& e) {
    result.status = SolveStatus::kSolverError;
    result.message = e.what();
  }
  result.solve_time_s =
      std::chrono::duration<double>(SolveRequest::Clock::now() - request.started).count();
  result.solve_cpu_time_s = thread_cpu_seconds() - cpu_started;

  result.initial_cost = ocp.cost(request.initial);
  if (result.u.size() != n || !result.u.allFinite()) {
    if (result.status != SolveStatus::kSolverError) {
      result.status = SolveStatus::kNumericalError;
      result.message = "back end returned no finite point of size " + std::to_string(n);
    }
    return result;
  }
  Eigen::VectorXd gradient;
  result.cost = ocp.cost_gradient(result.u, gradient);
  result.max_bound_violation = ocp.max_bound_violation(result.u);
  result.projected_gradient_norm = ocp.projected_gradient_norm(result.u, gradient);
  result.stationarity = stationarity(ocp, result.u, gradient, result.cost);
  if (!std::isfinite(result.cost) && is_success(result.status)) {
    result.status = SolveStatus::kNumericalError;
    result.message = "cost is not finite at the returned point";
  }
  if (result.status == SolveStatus::kConverged) verify_claim(ocp, gradient, result);
  return result;
}

// A convergence claim stands only if the framework's check finds no lower
// point, at the threshold of the precision the answer was computed in:
// neither along the gradient and Newton arcs nor by a few projected Newton
// iterations in double.
void Solver::verify_claim(const Ocp& ocp, const Eigen::VectorXd& gradient,
                          SolveResult& result) const {
  const double threshold = verified_decrease_threshold(precision_, kVerifiedDecrease);
  const ClaimCheck check = check_claim(ocp, result.u, gradient, result.cost, threshold);
  result.verified_decrease = check.relative_decrease;
  if (check.relative_decrease <= threshold) return;
  result.status = SolveStatus::kNotConverged;
  const std::string refuted_by = check.by_newton ? "projected Newton in double (" +
                                                       std::to_string(kNewtonCheckIterations) +
                                                       " iterations at most)"
                                                 : "a step along the gradient or Newton arc";
  char decrease[32];
  std::snprintf(decrease, sizeof decrease, "%.2g", check.relative_decrease);
  result.message = "claimed converged (" + result.message + "), but " +
                   (std::isinf(check.relative_decrease)
                        ? std::string("J's derivatives are not finite there")
                        : refuted_by + " lowers J by " + std::string(decrease) + " |J|");
}

}  // namespace hst
