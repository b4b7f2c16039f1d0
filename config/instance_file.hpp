// Reading OCP instances (one NMPC step of the paper's problem) and parameter
// sets from YAML, and writing an instance back in the same format. The format
// is documented in docs/instance-format.md; every error is a ConfigError
// naming the file, the YAML path and the line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "config/yaml_map.hpp"
#include "core/config_error.hpp"
#include "core/ocp.hpp"
#include "solvers/solver.hpp"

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

// Pieces of the format that scenario and campaign files share.
CostOptions parse_cost(YAML::Node node, const std::string& path, Objective objective);
// A state: alpha_M in [-0.5, 1.5], alpha_P in [-1.5, 1.5] (an estimate may
// lie a little outside the physical box), |dp| and |omega_M| below the
// bounds below. Required.
inline constexpr double kDisplacementMargin = 0.5;
// Every seed a file gives: a non-negative int, so that it converts to the
// generators' unsigned without wrapping.
inline constexpr int kMaxSeed = 2147483647;
inline constexpr double kMaxAbsPressurePa = 1e8;  // 1000 bar
inline constexpr double kMaxAbsSpeedRadS = 1000.0;
State<double> parse_state(YamlMap& parent, const std::string& key);
SolveBudget parse_budget(YAML::Node node, const std::string& path);
// horizon in [1, kMaxHorizon], sampling_time_s in (0, kMaxSamplingTime].
void read_horizon_and_sampling_time(YamlMap& map, OcpDefinition& definition);

OcpInstance parse_instance(const YAML::Node& root);

// The parsed file; a missing file or a YAML syntax error is a ConfigError
// naming the file (and the line).
YAML::Node read_yaml_file(const std::string& filename);

// Adds the file name to every error, including YAML syntax errors.
OcpInstance load_instance_file(const std::string& filename);

// What the instance was: parameter set, objective, cost variant, N, Ts, ...
nlohmann::ordered_json describe(const OcpDefinition& definition);
// The instance in the input format (parameters as rostock_like with every
// value given), so that it parses back as it was.
nlohmann::ordered_json to_instance_json(const OcpDefinition& definition,
                                        const std::optional<Eigen::VectorXd>& initial_guess);

}  // namespace hst
