// The verified optimum J* of one closed-loop step's OCP, found outside the
// timed path so that a run can say how far its solver's answer u stood from
// it: suboptimality = (J(u) - J*) / max(|J*|, 1e-12), the open loop's
// definition (docs/results.md). J* is the lowest verified cost of
// projected_newton at a tight tolerance started from u, from the step's
// warm start when u is not verified, and of u itself when it is.
#pragma once

#include <optional>

#include "core/ocp.hpp"
#include "solvers/projected_newton.hpp"

namespace hst {

struct StepOptimum {
  double cost = std::nan("");           // J*; NaN when no candidate verified
  double suboptimality = std::nan("");  // of the solver's answer; NaN without J* or answer
};

// (J - J*) / max(|J*|, 1e-12), the open loop's too: NaN when either is NaN.
double relative_suboptimality(double cost, double optimal_cost);

class StepOptimumSearch {
 public:
  StepOptimumSearch();
  // `answer` is the solver's result on `ocp`; `warm` the guess it was handed.
  StepOptimum find(const Ocp& ocp, const SolveResult& answer,
                   const std::optional<Eigen::VectorXd>& warm);

 private:
  ProjectedNewton newton_;
};

}  // namespace hst
