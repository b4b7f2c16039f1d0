#include "experiments/open_loop.hpp"

#include <algorithm>
#include <cmath>

#include "experiments/step_optimum.hpp"
#include "solvers/projected_newton/projected_newton.hpp"


namespace hst {
namespace {

// Where a result stands against the best known cost (OpenLoopRow::outcome).
std::string outcome(const Ocp& ocp, const SolveResult& r, double suboptimality) {
  if (!r.has_usable_point()) return "no_point";
  if (suboptimality <= 1e-8) return "optimal";
  const SolveResult local = ProjectedNewton({}).solve(ocp, r.u);
  const bool lower = local.has_usable_point() && local.cost < r.cost - 1e-8 * std::abs(r.cost);
  return lower ? "premature_stop" : "local_minimum";
}

OpenLoopRow solve_repeatedly(const ProblemInstance& p, int index, const std::string& start,
                             const std::optional<Eigen::VectorXd>& guess,
                             const Controller& controller, int repeats, const MakeSolver& make) {
  const Ocp ocp(p.definition);
  std::vector<double> times;
  SolveResult r;
  for (int i = 0; i < repeats; ++i) {
    const auto solver = make(controller);
    r = solver->solve(ocp, guess, controller.budget);
    times.push_back(r.solve_time_s);
  }
  std::sort(times.begin(), times.end());
  const double J_star = p.best_known_cost;
  const double suboptimality = relative_suboptimality(r.cost, J_star);
  return {
      .instance = index,
      .source = p.source,
      .start = start,
      .sampling_time_s = p.definition.sampling_time_s,
      .status = std::string(to_string(r.status)),
      .success = is_success(r.status),
      .claimed_converged =
          r.status == SolveStatus::kConverged || r.status == SolveStatus::kNotConverged,
      .cost = r.cost,
      .best_known_cost = J_star,
      .suboptimality = suboptimality,
      .outcome = outcome(ocp, r, suboptimality),
      .max_bound_violation = r.max_bound_violation,
      .projected_gradient_norm = r.projected_gradient_norm,
      .stationarity = r.stationarity,
      .verified_decrease = r.verified_decrease,
      .iterations = r.iterations,
      .cost_evaluations = r.cost_evaluations,
      .gradient_evaluations = r.gradient_evaluations,
      .hessian_evaluations = r.hessian_evaluations,
      .median_time_s = times[times.size() / 2],
      .min_time_s = times.front(),
      .message = r.message,
  };
}

}  // namespace

std::optional<std::vector<OpenLoopRow>> solve_problem_set(const ProblemSet& set,
                                                          const Controller& controller, int repeats,
                                                          const MakeSolver& make,
                                                          const std::atomic<bool>* stop) {
  std::vector<OpenLoopRow> rows;
  for (std::size_t i = 0; i < set.instances.size(); ++i) {
    if (stop && stop->load()) return std::nullopt;
    const ProblemInstance& p = set.instances[i];
    const int index = static_cast<int>(i);
    rows.push_back(solve_repeatedly(p, index, "cold", std::nullopt, controller, repeats, make));
    if (p.warm_start) {
      rows.push_back(solve_repeatedly(p, index, "warm", p.warm_start, controller, repeats, make));
    }
  }
  return rows;
}

}  // namespace hst
