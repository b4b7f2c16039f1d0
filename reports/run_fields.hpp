// What a run record says, read through the schema's names: resolved
// numbers, the scenarios and their units. Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/results_folder.hpp"

namespace hst::report::detail {

// A number of the run's resolved block (NaN for a run file without one).
double resolved_number(const ClosedLoopRecord& run, const char* key, std::size_t index = 0);
// The scenario's settling time as the run resolved it (0 if none).
double resolved_settling(const ClosedLoopRecord& run);
// The scenarios in the campaign's order.
std::vector<std::string> scenarios_of(const ResultsFolder& r);
// The tracked output's unit in a run or a scenario: rad/s, or N m for torque.
std::string unit_of(const ClosedLoopRecord& run);
std::string unit_of(const ResultsFolder& r, const std::string& scenario);

}  // namespace hst::report::detail
