// Reading OCP instances (one NMPC step of the paper's problem) and parameter
// sets from YAML. The format is documented in docs/instance-format.md; every
// error is a ConfigError naming the file, the YAML path and the line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <numbers>
#include <optional>
#include <string>

#include "core/config_error.hpp"
#include "core/ocp.hpp"
#include "solvers/solver.hpp"
#include "solvers/yaml_map.hpp"

namespace hst {

struct OcpInstance {
  OcpDefinition definition;
  std::optional<Eigen::VectorXd> initial_guess;
  std::string solver_name = "coordinate_newton";
  YAML::Node solver_options;
  SolveBudget budget;
};

// `parameters:` either names a set (`rostock_like`) or is a mapping with an
// optional `set` and any parameter overrides.
HstParameters parse_parameters(const YAML::Node& node, const std::string& path);

// Users type pump speeds in rpm (`pump_speed_rpm`); inside, rad/s.
inline constexpr double kRpmToRadPerSecond = 2.0 * std::numbers::pi / 60.0;

// Pieces of the format that scenario and campaign files share.
CostOptions parse_cost(YAML::Node node, const std::string& path, Objective objective);
State<double> parse_state(YamlMap& parent, const std::string& key);  // required
SolveBudget parse_budget(YAML::Node node, const std::string& path);

OcpInstance parse_instance(const YAML::Node& root);

// The parsed file; a missing file or a YAML syntax error is a ConfigError
// naming the file (and the line).
YAML::Node read_yaml_file(const std::string& filename);

// Adds the file name to every error, including YAML syntax errors.
OcpInstance load_instance_file(const std::string& filename);

}  // namespace hst
