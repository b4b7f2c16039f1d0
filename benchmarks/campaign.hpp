// A campaign file (configs/README.md): parameter sets, scenarios, controllers,
// experiments (scenarios x controllers x sweeps x seeds) and open-loop
// problem sets, expanded into runs with stable ids. Everything is parsed and
// every solver is built at load time, so a bad campaign fails before the
// first run, with the YAML path and line of the mistake.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/controller.hpp"
#include "benchmarks/scenario.hpp"

namespace hst {

struct ClosedLoopRun {
  std::string id;  // "cl-" + hash of `definition`
  std::string experiment;
  std::string variant;  // the sweep values, e.g. "discretisation=euler", or ""
  Scenario scenario;
  Controller controller;
  unsigned seed = 1;
  nlohmann::ordered_json definition;  // resolved scenario and controller, seed
};

// Instances drawn uniformly within plausible operating ranges.
struct RandomProblems {
  int count = 20;
  unsigned seed = 1;
  Objective objective = Objective::kVelocity;
  int horizon = 5;
  Discretisation discretisation = Discretisation::kHeun;
};

// Instances taken every `every` steps of closed-loop runs of `scenarios`
// under `controller`, each with the warm start that controller was given.
struct HarvestedProblems {
  std::vector<Scenario> scenarios;
  std::vector<Controller> controllers;  // one per scenario (its objective)
  int every = 40;
  unsigned seed = 1;
};

struct ProblemSetSpec {
  std::string id;  // "ps-" + hash of `definition`
  std::string name;
  std::optional<RandomProblems> random;
  std::optional<HarvestedProblems> harvest;
  std::string file;  // a stored problem set (an earlier campaign's, say)
  nlohmann::ordered_json definition;
};

struct OpenLoopRun {
  std::string id;  // "ol-" + hash of `definition`
  std::string problem_set_id;
  std::string problem_set;
  Controller controller;
  int repeats = 5;  // timed solves per instance and start; the median is kept
  nlohmann::ordered_json definition;
};

struct Campaign {
  std::string name;
  std::string file;
  std::string output_dir;  // relative paths resolve against the working directory
  std::vector<ClosedLoopRun> closed_loop;
  std::vector<ProblemSetSpec> problem_sets;
  std::vector<OpenLoopRun> open_loop;
  nlohmann::ordered_json resolved;  // the whole expanded campaign, for the manifest
};

// Throws ConfigError naming the file, the YAML path and the line.
Campaign load_campaign(const std::string& filename);

// FNV-1a over the compact dump, as 12 hex digits: stable across machines.
std::string definition_hash(const nlohmann::ordered_json& definition);

nlohmann::ordered_json yaml_to_json(const YAML::Node& node);

}  // namespace hst
