// A closed-loop run as result files (docs/results.md): the per-step
// trajectory as CSV, the summary metrics as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "benchmarks/closed_loop.hpp"

namespace hst {

// One header line, then one row per sampling step; columns in docs/results.md.
void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result);

nlohmann::ordered_json to_json(const ClosedLoopSummary& summary);

}  // namespace hst
