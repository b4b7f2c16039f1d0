// The open-loop comparison: one solver configuration solves every instance
// of a problem set, cold (no initial guess) and warm (the harvested warm
// start), each `repeats` times with a fresh solver so that no state carries
// over; the median time is kept. Summaries per solver and tolerance profile
// (qpbenchmark's idea): success rate, shifted geometric mean of time, and the
// time ratios of Dolan-More performance profiles.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/controller.hpp"
#include "benchmarks/problem_set.hpp"

namespace hst {

using MakeSolver = std::function<std::unique_ptr<Solver>(const Controller&)>;

struct OpenLoopRow {
  int instance;
  std::string source;
  std::string start;  // "cold" or "warm"
  double sampling_time_s;
  std::string status;
  bool success;
  double cost, best_known_cost, suboptimality;  // (J - J*) / max(|J*|, 1e-12)
  double max_bound_violation, projected_gradient_norm;
  int iterations, cost_evaluations, gradient_evaluations, hessian_evaluations;
  double median_time_s, min_time_s;
  std::string message;
};

// nullopt if `stop` was raised.
std::optional<std::vector<OpenLoopRow>> solve_problem_set(const ProblemSet& set,
                                                          const Controller& controller, int repeats,
                                                          const MakeSolver& make,
                                                          const std::atomic<bool>* stop = nullptr);

nlohmann::ordered_json to_json(const OpenLoopRow& row);

struct ToleranceProfile {
  const char* name;
  double max_suboptimality;
};
// high 1e-9, medium 1e-6, low 1e-3 relative suboptimality.
const std::vector<ToleranceProfile>& tolerance_profiles();

// The shifted geometric mean exp(mean(log(t + shift))) - shift: the shift
// keeps times far below it from dominating.
double shifted_geometric_mean(const std::vector<double>& times, double shift);

}  // namespace hst
