#include "reports/run_fields.hpp"

#include <cmath>
#include <set>

#include "reports/format.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {

// A number of the run's resolved block (NaN for a run file without one).
double resolved_number(const ClosedLoopRecord& run, const char* key, std::size_t index) {
  const Json& value = at(at(run.record, schema::key::kResolved), key);
  return number(value.is_array() && index < value.size() ? value[index] : value);
}

// The scenario's settling time as the run resolved it (0 if none).
double resolved_settling(const ClosedLoopRecord& run) {
  const double t = resolved_number(run, schema::resolved::kSettlingTime);
  return std::isfinite(t) ? t : 0.0;
}

std::vector<std::string> scenarios_of(const ResultsFolder& r) {
  std::vector<std::string> names;
  for (const ClosedLoopRecord& run : r.runs) {
    if (std::find(names.begin(), names.end(), run.scenario) == names.end()) {
      names.push_back(run.scenario);
    }
  }
  return names;
}

// The tracked output's unit in a scenario: rad/s, or N m for torque.
std::string unit_of(const ClosedLoopRecord& run) {
  return run.objective == "torque" ? "N m" : "rad/s";
}

std::string unit_of(const ResultsFolder& r, const std::string& scenario) {
  for (const ClosedLoopRecord& run : r.runs) {
    if (run.scenario == scenario) return unit_of(run);
  }
  return "rad/s";
}

}  // namespace hst::report::detail
