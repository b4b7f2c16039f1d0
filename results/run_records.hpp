// Runs as result files (docs/results.md): a closed-loop run's per-step
// trajectory as CSV and its summary metrics as JSON; an open-loop row as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "experiments/closed_loop.hpp"
#include "experiments/open_loop.hpp"
#include "results/metrics.hpp"

namespace hst {

// One header line, then one row per sampling step; columns in docs/results.md.
void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result);

nlohmann::ordered_json to_json(const ClosedLoopSummary& summary);
nlohmann::ordered_json to_json(const OpenLoopRow& row);

}  // namespace hst
