// Problem sets: a campaign's open-loop section (its problem sets and the
// runs that solve them), and the sets as JSON files: each instance in the
// instance format (docs/instance-format.md) with its best known cost, so
// that a set parses back exactly as it was stored.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "config/campaign_catalog.hpp"
#include "config/yaml_map.hpp"
#include "experiments/problem_set.hpp"
#include "experiments/runs.hpp"

namespace hst {

nlohmann::ordered_json to_json(const ProblemSet& set);
// Throws ConfigError naming `path` for a malformed set.
ProblemSet problem_set_from_json(const nlohmann::json& json, const std::string& path);
ProblemSet load_problem_set_file(const std::string& filename);

// The campaign's `open_loop` section, if any, into its problem sets and
// open-loop runs (each controller on each set), with their ids.
void parse_open_loop(YamlMap& root, const CampaignCatalog& catalog, Campaign& c);

}  // namespace hst
