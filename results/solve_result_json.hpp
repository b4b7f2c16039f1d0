// SolveResult as JSON (nlohmann): the form `hstbench solve` prints and run
// files keep. Non-finite numbers become null.
#pragma once

#include <nlohmann/json.hpp>

#include "solvers/solve_result.hpp"

namespace hst {

// A number, or null when it is not finite (JSON has no NaN).
nlohmann::ordered_json json_number(double value);

nlohmann::ordered_json to_json(const SolveResult& result);

}  // namespace hst
