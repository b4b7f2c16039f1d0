// Problem sets as JSON files: each instance in the instance format
// (docs/instance-format.md) with its best known cost, so that a set parses
// back exactly as it was stored.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "experiments/problem_set.hpp"

namespace hst {

nlohmann::ordered_json to_json(const ProblemSet& set);
// Throws ConfigError naming `path` for a malformed set.
ProblemSet problem_set_from_json(const nlohmann::json& json, const std::string& path);
ProblemSet load_problem_set_file(const std::string& filename);

}  // namespace hst
