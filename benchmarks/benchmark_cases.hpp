// The solver benchmark's cases, shared by the timing program
// (solver_benchmarks.cpp) and the instruction counts
// (instruction_counts.cpp): four closed-loop steps at N = 5 (Euler-Heun) and
// the transition step at N = 5 to 160, each with the warm starts a closed
// loop would give, and the solver configurations run on them.
#pragma once

#include <string>
#include <vector>

#include "core/ocp.hpp"

namespace hst {

struct Instance {
  std::string name;
  Ocp ocp;
  Eigen::VectorXd warm_start;            // previous step's solution, shifted
  Eigen::VectorXd warm_start_drop_last;  // the same without its last input
  double reference_cost;                 // Ipopt's at tol 1e-10
};

// velocity_range1, velocity_transition, velocity_range2 and torque, at N = 5.
const std::vector<Instance>& instances();
// velocity_transition_N5 .. _N160, and _rate_N5, _rate_N40 with the
// input-rate term on (w_du_M = w_du_P = w1, u_0 the previous step's first
// input).
const std::vector<Instance>& horizon_instances();

struct SolverConfig {
  const char* label;
  const char* solver;
  const char* options;  // YAML
};

// Every back end, on instances().
extern const std::vector<SolverConfig> kConfigs;
// projected_newton's steps on horizon_instances(): `auto` is dense up to N = 10.
extern const std::vector<SolverConfig> kHorizonConfigs;

}  // namespace hst
