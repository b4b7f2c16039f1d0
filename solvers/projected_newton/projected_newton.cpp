// projected_newton behind the Solver interface: options checked, a minimiser kept per horizon.
#include "solvers/projected_newton/projected_newton.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/config_error.hpp"
#include "solvers/convergence_check.hpp"
#include "solvers/projected_newton/minimiser.hpp"

namespace hst {

using projected_newton::kFixedCapacity;
using projected_newton::Minimiser;

// Iteration storage for one real type: fixed capacity for short horizons.
template <typename T>
struct MinimiserSlots {
  std::unique_ptr<Minimiser<T, kFixedCapacity>> small;
  std::unique_ptr<Minimiser<T, Eigen::Dynamic>> large;
};

struct ProjectedNewton::Storage {
  MinimiserSlots<double> in_double;
  MinimiserSlots<float> in_single;
  // The problem rounded to float, for a single-precision solve: updated in
  // place from one step to the next of the same problem.
  std::optional<BasicOcp<float>> single;
};

void ProjectedNewtonOptions::validate() const {
  if (!(tolerance > 0.0)) throw ConfigError("tolerance", "must be positive");
  if (max_iterations < 1) throw ConfigError("max_iterations", "must be at least 1");
  if (!(armijo > 0.0 && armijo < 0.5)) throw ConfigError("armijo", "must lie in (0, 0.5)");
  if (!(backtracking > 0.0 && backtracking < 1.0)) {
    throw ConfigError("backtracking", "must lie in (0, 1)");
  }
  if (!(active_set_epsilon >= 0.0)) {
    throw ConfigError("active_set_epsilon", "must not be negative");
  }
}

ProjectedNewton::ProjectedNewton(const ProjectedNewtonOptions& options)
    : Solver("projected_newton", options.initial_guess, options.max_iterations,
             ZeroStart::kProjected, options.precision),
      options_(options),
      storage_(std::make_unique<Storage>()) {
  options_.validate();
}

ProjectedNewton::~ProjectedNewton() = default;

namespace {

template <typename Minimiser>
Minimiser& storage_for(std::unique_ptr<Minimiser>& slot, int horizon, bool structured,
                       const ProjectedNewtonOptions& options) {
  if (!slot || slot->horizon() != horizon || slot->structured() != structured) {
    slot = std::make_unique<Minimiser>(horizon, structured, options);
  }
  return *slot;
}

template <typename T>
void run_minimiser(MinimiserSlots<T>& slots, const BasicOcp<T>& ocp, const SolveRequest& request,
                   SolveResult& result, const ProjectedNewtonOptions& options) {
  const bool small = ocp.num_variables() <= kFixedCapacity;
  const bool structured =
      options.step == NewtonStep::kRiccati || (options.step == NewtonStep::kAuto && !small);
  if (small) {
    storage_for(slots.small, ocp.horizon(), structured, options).run(ocp, request, result);
  } else {
    storage_for(slots.large, ocp.horizon(), structured, options).run(ocp, request, result);
  }
}

}  // namespace

double newton_iterations_decrease(const Ocp& ocp, const Eigen::VectorXd& u, double cost) {
  ProjectedNewtonOptions options;
  if (!ocp.is_sum_of_squares()) options.hessian = NewtonHessian::kExact;
  SolveRequest request;
  request.initial = u;
  request.max_iterations = kNewtonCheckIterations;
  request.started = SolveRequest::Clock::now();
  SolveResult step;
  MinimiserSlots<double> slots;
  try {
    run_minimiser(slots, ocp, request, step, options);
  } catch (const std::runtime_error&) {
    return 0.0;  // no step: nothing shown
  }
  if (step.u.size() != u.size() || !step.u.allFinite()) return 0.0;
  const double lower = ocp.cost(step.u);
  return std::isfinite(lower) ? std::max(0.0, (cost - lower) / cost_scale(cost)) : 0.0;
}

ClaimCheck check_claim(const Ocp& ocp, const Eigen::VectorXd& u, const Eigen::VectorXd& gradient,
                       double cost, double threshold) {
  const VerificationResult arcs = verify_stationarity(ocp, u, gradient, cost, threshold);
  if (!arcs.verified()) return {arcs.relative_decrease, false};
  return {std::max(arcs.relative_decrease, newton_iterations_decrease(ocp, u, cost)), true};
}

void ProjectedNewton::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  if (options_.hessian == NewtonHessian::kGaussNewton && !ocp.is_sum_of_squares()) {
    // The problem, not the program, is at fault: a status (Solver::solve).
    throw std::runtime_error(
        "the Gauss-Newton Hessian needs weights that are not negative (hessian: exact does not)");
  }
  if (options_.precision == Precision::kSingle) {
    const BasicOcp<float>& single = problem_in(storage_->single, ocp.definition());
    run_minimiser(storage_->in_single, single, request, result, options_);
  } else {
    run_minimiser(storage_->in_double, ocp, request, result, options_);
  }
  if (result.message.empty()) {
    result.message = std::string(to_string(result.status)) + " after " +
                     std::to_string(result.iterations) + " iterations";
  }
}

}  // namespace hst
