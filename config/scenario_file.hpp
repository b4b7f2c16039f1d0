// Reading scenario files (configs/README.md; configs/scenarios/ holds the
// paper's four) into a Scenario.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "experiments/scenario.hpp"

namespace hst {

// Every error is a ConfigError naming `path` and the key.
Scenario parse_scenario(const YAML::Node& node, const std::string& path);
Scenario load_scenario_file(const std::string& filename);

}  // namespace hst
