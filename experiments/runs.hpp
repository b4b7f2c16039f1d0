// What a campaign runs, expanded: closed-loop runs (a scenario, a controller
// and a seed), problem-set specifications and open-loop runs, each with a
// stable id, the hash of its resolved definition.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/controller.hpp"
#include "experiments/scenario.hpp"

namespace hst {

struct ClosedLoopRun {
  std::string id;  // "cl-" + hash of `definition`
  std::string experiment;
  std::string variant;  // the sweep values, e.g. "discretisation=euler", or ""
  Scenario scenario;
  Controller controller;
  unsigned seed = 1;
  nlohmann::ordered_json definition;  // resolved scenario and controller, seed
  // The first run of its controller on a target, in the campaign's order,
  // measures its instruction mix: the cycles an instruction are the
  // controller's, whatever the scenario (docs/embedded.md, "Cycles").
  bool measures_instruction_mix = false;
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
  std::vector<std::string> notes;   // valid but likely not meant, each with its path
};

}  // namespace hst
