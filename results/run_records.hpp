// Runs as result files (docs/results.md): a closed-loop run's per-step
// trajectory as CSV and its summary as a record (an open-loop row is one already).
#pragma once

#include <ostream>

#include "experiments/closed_loop.hpp"
#include "experiments/open_loop.hpp"
#include "results/metrics.hpp"
#include "results/records.hpp"

namespace hst {

// One header line, then one row per sampling step; columns in docs/results.md.
void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result);

// The summary as its record (results/records.hpp), which writes it:
// record::to_json.
record::ClosedLoopSummary to_record(const ClosedLoopSummary& summary);

}  // namespace hst
