// A controller: which solver with which options, and the OCP it solves at
// each sampling step (model parameters, horizon N, Ts, discretisation, cost
// variant and weights, warm start, budget). Read from YAML by
// config/controller_file.hpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "core/ocp.hpp"
#include "core/shift.hpp"
#include "solvers/solver.hpp"

namespace hst {

struct Controller {
  std::string name;
  std::string path;  // where it was defined, for messages
  std::string solver;
  YAML::Node options;
  OcpDefinition ocp;  // x0, exogenous inputs and reference are set per step
  bool warm_start = true;
  Shift shift = Shift::kRepeatLast;  // how the previous solution becomes the warm start
  SolveBudget budget;
  // The real-time deadline for one solve: the budget's wall time, else Ts.
  double deadline_s() const;

  std::unique_ptr<Solver> make_solver() const;
};

}  // namespace hst
