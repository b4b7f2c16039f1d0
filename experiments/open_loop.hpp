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
#include "results/records.hpp"

namespace hst {

using MakeSolver = std::function<std::unique_ptr<Solver>(const Controller&)>;

using OpenLoopRow = record::OpenLoopRow;  // one solve: a row of the open-loop record

// nullopt if `stop` was raised.
std::optional<std::vector<OpenLoopRow>> solve_problem_set(const ProblemSet& set,
                                                          const Controller& controller, int repeats,
                                                          const MakeSolver& make,
                                                          const std::atomic<bool>* stop = nullptr);

}  // namespace hst
