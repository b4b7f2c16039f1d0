// SolveResult as JSON (nlohmann): the form `hstbench solve` prints and the
// results store will keep. Non-finite numbers become null.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "core/ocp.hpp"
#include "solvers/solve_result.hpp"

namespace hst {

// A number, or null when it is not finite (JSON has no NaN).
nlohmann::ordered_json json_number(double value);

nlohmann::ordered_json to_json(const SolveResult& result);
// What the instance was: parameter set, objective, cost variant, N, Ts, ...
nlohmann::ordered_json describe(const OcpDefinition& definition);
// The instance in the input format of docs/instance-format.md (parameters as
// rostock_like with every value given), so that it parses back as it was.
nlohmann::ordered_json to_instance_json(const OcpDefinition& definition,
                                        const std::optional<Eigen::VectorXd>& initial_guess);

}  // namespace hst
