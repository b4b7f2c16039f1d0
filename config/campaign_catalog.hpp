// What a campaign file defines by name, as its loader has read it: the
// scenarios and the controllers, parsed and as YAML (so that a sweep or an
// objective can parse them again). Experiments and open-loop sections name
// them.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "config/controller_file.hpp"
#include "experiments/scenario.hpp"

namespace hst {

struct CampaignCatalog {
  std::string file;  // the campaign file: paths in it are relative to its folder
  std::vector<std::string> scenario_names, controller_names;  // in the file's order
  std::map<std::string, Scenario> scenarios;
  std::map<std::string, YAML::Node> scenario_yaml;
  std::map<std::string, std::pair<YAML::Node, std::string>> controller_yaml;  // with its path

  // Controller `name` as `yaml` gives it, for a scenario's objective.
  Controller controller_for(const std::string& name, Objective objective,
                            const YAML::Node& yaml) const {
    return parse_controller(yaml, controller_yaml.at(name).second, objective);
  }
};

}  // namespace hst
