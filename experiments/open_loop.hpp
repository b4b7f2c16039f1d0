// The open-loop comparison: one solver configuration solves every instance
// of a problem set, cold (no initial guess) and warm (the harvested warm
// start), each `repeats` times with a fresh solver so that no state carries
// over; the median time is kept. Its summaries are in results/metrics.hpp.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "experiments/controller.hpp"
#include "experiments/problem_set.hpp"

namespace hst {

using MakeSolver = std::function<std::unique_ptr<Solver>(const Controller&)>;

struct OpenLoopRow {
  int instance;
  std::string source;
  std::string start;  // "cold" or "warm"
  double sampling_time_s;
  std::string status;
  bool success;
  bool claimed_converged;  // the back end claimed convergence (verified or not)
  double cost, best_known_cost, suboptimality;  // (J - J*) / max(|J*|, 1e-12)
  // optimal (within 1e-8 of J*), local_minimum (above it, and a local solve
  // from the point finds nothing lower), premature_stop (it does), or
  // no_point (the solver returned no usable point).
  std::string outcome;
  double max_bound_violation, projected_gradient_norm, stationarity, verified_decrease;
  int iterations, cost_evaluations, gradient_evaluations, hessian_evaluations;
  double median_time_s, min_time_s;
  std::string message;
};

// nullopt if `stop` was raised.
std::optional<std::vector<OpenLoopRow>> solve_problem_set(const ProblemSet& set,
                                                          const Controller& controller, int repeats,
                                                          const MakeSolver& make,
                                                          const std::atomic<bool>* stop = nullptr);

}  // namespace hst
