// The best known solution of one OCP instance: the problem is not convex,
// and different starts reach different stationary points, so it is the
// lowest verified result (the framework's check passed, bounds to 1e-12) of
// Ipopt at tol 1e-10 and projected_newton, each from zeros and from the warm
// start (when there is one), and each from the other's points.
#pragma once

#include <optional>
#include <string>

#include "core/ocp.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst {

struct BestKnown {
  std::optional<SolveResult> result;  // none when no candidate verified
  std::string by;                     // "ipopt cold", "projected_newton from ipopt", ...
};

class BestKnownSearch {
 public:
  BestKnownSearch();
  BestKnown find(const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm_start = std::nullopt);

 private:
  IpoptSolver ipopt_;
  ProjectedNewton newton_;
};

}  // namespace hst
