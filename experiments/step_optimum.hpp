// The verified optimum J* of one closed-loop step's OCP, found outside the
// timed path so that a run can say how far its solver's answer u stood from
// it: suboptimality = (J(u) - J*) / max(|J*|, 1e-12), the open loop's
// definition (docs/results.md). J* is the lowest verified cost of u itself
// and of projected_newton at a tight tolerance from u and from the step's
// warm start; on every kZerosEvery-th step also from zeros, and on every
// kIpoptEvery-th of Ipopt at tol 1e-10 from the warm start: not only the
// basin the solver under test found.
#pragma once

#include <optional>

#include "core/ocp.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst {

struct StepOptimum {
  double cost = std::nan("");           // J*; NaN when no candidate verified
  double suboptimality = std::nan("");  // of the solver's answer; NaN without J* or answer
};

// (J - J*) / max(|J*|, 1e-12), the open loop's too: NaN when either is NaN.
double relative_suboptimality(double cost, double optimal_cost);

class StepOptimumSearch {
 public:
  // At N = 5 a solve from zeros costs 1.6 warm ones (170k against 106k
  // instructions) and Ipopt's 6 to 12 ms some hundred: on every step they
  // would double the default campaign's time.
  static constexpr int kZerosEvery = 10;
  static constexpr int kIpoptEvery = 100;
  struct Starts {
    bool zeros = false, ipopt = false;
  };
  static Starts starts_at(int step) {
    return {step % kZerosEvery == 0, step % kIpoptEvery == 0};
  }

  StepOptimumSearch();
  // `answer` is the solver's result on `ocp`; `warm` the guess it was handed;
  // `starts` adds the candidates from zeros and Ipopt's (starts_at(step)).
  StepOptimum find(const Ocp& ocp, const SolveResult& answer,
                   const std::optional<Eigen::VectorXd>& warm, Starts starts = {true, true});

 private:
  ProjectedNewton newton_;
  IpoptSolver ipopt_;
};

}  // namespace hst
