#include "experiments/step_optimum.hpp"

#include <algorithm>
#include <cmath>

namespace hst {

double relative_suboptimality(double cost, double optimal_cost) {
  return (cost - optimal_cost) / std::max(std::abs(optimal_cost), 1e-12);  // NaN stays NaN
}

// Tighter than the solvers' defaults: the reference must sit below any
// answer it judges. The framework's check still decides `converged`.
StepOptimumSearch::StepOptimumSearch()
    : newton_({.tolerance = 1e-10, .max_iterations = 200}),
      ipopt_({.tolerance = 1e-10, .max_iterations = 3000}) {}

StepOptimum StepOptimumSearch::find(const Ocp& ocp, const SolveResult& answer,
                                    const std::optional<Eigen::VectorXd>& warm, Starts starts) {
  StepOptimum best;
  const auto consider = [&](const SolveResult& r) {
    const bool verified = r.status == SolveStatus::kConverged && r.max_bound_violation <= 1e-12;
    if (verified && !(r.cost >= best.cost)) best.cost = r.cost;  // NaN compares false
  };
  consider(answer);
  if (answer.has_usable_point()) consider(newton_.solve(ocp, answer.u));
  if (warm) consider(newton_.solve(ocp, *warm));
  if (starts.zeros) consider(newton_.solve(ocp));
  if (starts.ipopt) consider(ipopt_.solve(ocp, warm));
  if (answer.has_usable_point())
    best.suboptimality = relative_suboptimality(answer.cost, best.cost);
  return best;
}

}  // namespace hst
