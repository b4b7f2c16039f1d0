// SolveResult as JSON (nlohmann): the form `hstbench solve` prints and the
// results store will keep. Non-finite numbers become null.
#pragma once

#include <nlohmann/json.hpp>

#include "core/ocp.hpp"
#include "solvers/solve_result.hpp"

namespace hst {

nlohmann::ordered_json to_json(const SolveResult& result);
// What the instance was: parameter set, objective, cost variant, N, Ts, ...
nlohmann::ordered_json describe(const OcpDefinition& definition);

}  // namespace hst
