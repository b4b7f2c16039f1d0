// Open-loop problem sets: lists of OCP instances (the 2N-variable problem of
// one NMPC step), harvested from closed-loop runs or drawn at random, each
// with the best cost known for it (Ipopt at tol 1e-10 and projected_newton,
// lowest wins). Stored as JSON in the instance format, so a set can be shared,
// reused by another campaign, or solved one instance at a time.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/campaign.hpp"
#include "core/ocp.hpp"

namespace hst {

struct ProblemInstance {
  std::string source;  // where it came from: "velocity_constant step 40", "random 3"
  OcpDefinition definition;
  std::optional<Eigen::VectorXd> warm_start;  // what the harvesting controller was given
  double best_known_cost = 0.0;
  std::string best_known_by;
};

struct ProblemSet {
  std::string name;
  std::vector<ProblemInstance> instances;
};

// Builds the set (running the harvesting closed loops if needed) and finds
// each instance's best known cost. Returns nullopt if `stop` was raised.
std::optional<ProblemSet> build_problem_set(const ProblemSetSpec& spec,
                                            const std::atomic<bool>* stop = nullptr);

nlohmann::ordered_json to_json(const ProblemSet& set);
// Throws ConfigError naming `path` for a malformed set.
ProblemSet problem_set_from_json(const nlohmann::json& json, const std::string& path);
ProblemSet load_problem_set_file(const std::string& filename);

}  // namespace hst
