#include "experiments/best_known.hpp"

#include <vector>

namespace hst {

BestKnownSearch::BestKnownSearch()
    : ipopt_({.tolerance = 1e-10, .max_iterations = 3000}), newton_({}) {}

BestKnown BestKnownSearch::find(const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm_start) {
  BestKnown best;
  const auto consider = [&](const SolveResult& r, const std::string& how) {
    const bool verified = r.status == SolveStatus::kConverged && r.max_bound_violation <= 1e-12;
    if (verified && (!best.result || r.cost < best.result->cost)) best = {r, r.solver + " " + how};
  };
  std::vector<SolveResult> from_ipopt{ipopt_.solve(ocp)}, from_newton{newton_.solve(ocp)};
  consider(from_ipopt.back(), "cold");
  consider(from_newton.back(), "cold");
  if (warm_start) {
    from_ipopt.push_back(ipopt_.solve(ocp, warm_start));
    consider(from_ipopt.back(), "warm");
    from_newton.push_back(newton_.solve(ocp, warm_start));
    consider(from_newton.back(), "warm");
  }
  for (const SolveResult& r : from_ipopt) {
    if (r.has_usable_point()) consider(newton_.solve(ocp, r.u), "from ipopt");
  }
  for (const SolveResult& r : from_newton) {
    if (r.has_usable_point()) consider(ipopt_.solve(ocp, r.u), "from projected_newton");
  }
  return best;
}

}  // namespace hst
