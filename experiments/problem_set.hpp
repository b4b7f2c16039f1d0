// Open-loop problem sets: lists of OCP instances (the 2N-variable problem of
// one NMPC step), harvested from closed-loop runs or drawn at random, each
// with the best cost known for it (the lowest verified result of Ipopt at tol
// 1e-10 and projected_newton from several starts). Stored as JSON in the instance format
// (config/problem_set_file.hpp), so a set can be shared, reused by another
// campaign, or solved one instance at a time.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "experiments/runs.hpp"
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

// Builds a random or harvested set (running the harvesting closed loops) and
// finds each instance's best known cost. Returns nullopt if `stop` was raised.
std::optional<ProblemSet> build_problem_set(const ProblemSetSpec& spec,
                                            const std::atomic<bool>* stop = nullptr);

}  // namespace hst
