// A campaign's `verdict:` block (configs/README.md): the primary criterion
// and each criterion's equivalence margin, checked and resolved to the JSON
// the manifest records and the report reads (reports/verdict_section.cpp).
#pragma once

#include <nlohmann/json.hpp>

#include "config/yaml_map.hpp"

namespace hst {

// {"criterion": "closed_loop_cost" | "tracking", "margins": {criterion:
// {"relative": r} | {"absolute": a}}}; every default applied (the closed-loop
// cost, 5 % of the best mean for both). A missing node gives the defaults.
// A relative margin above 50 % is valid but likely a fraction mistaken for
// a percentage: a note in `notes` says so.
nlohmann::ordered_json parse_verdict_rules(YAML::Node node, const std::string& path,
                                           std::vector<std::string>& notes);

}  // namespace hst
