// A controller: which solver with which options, and the OCP it solves at
// each sampling step (model parameters, horizon N, Ts, discretisation, cost
// variant and weights, warm start, budget). Read from YAML by
// config/controller_file.hpp.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/ocp.hpp"
#include "core/shift.hpp"
#include "solvers/control_kernel.hpp"
#include "solvers/registry.hpp"

namespace hst {

// Where the controller runs: on the host, or on a target under QEMU in
// closed loop with the host's plant (processor in the loop,
// embedded/pil_link.hpp).
enum class ControllerTarget { kHost, kCortexM4F, kCortexM7 };
inline constexpr EnumNames<ControllerTarget, 3> kControllerTargetNames{
    {{ControllerTarget::kHost, "host"},
     {ControllerTarget::kCortexM4F, "cortex-m4f"},
     {ControllerTarget::kCortexM7, "cortex-m7"}}};

struct Controller {
  std::string name;
  std::string path;      // where it was defined, for messages
  SolverOptions solver;  // which back end, with every option resolved
  OcpDefinition ocp;     // x0, exogenous inputs and reference are set per step
  bool warm_start = true;
  Shift shift = Shift::kRepeatLast;  // how the previous solution becomes the warm start
  SolveBudget budget;
  ControllerTarget target = ControllerTarget::kHost;
  // The real-time deadline for one solve: the budget's wall time, else Ts.
  double deadline_s() const;

  // The solver's initial_guess option: kPrevious takes the previous solution unshifted.
  InitialGuess start() const;
  // How the control kernel turns the last usable solution into the next start.
  WarmStart warm_start_rule() const;

  std::string_view solver_name() const { return solver_entry(solver).name; }
  // The solver's precision option; double for a solver without one.
  Precision precision() const;
  std::unique_ptr<Solver> make_solver() const { return hst::make_solver(solver); }
};

}  // namespace hst
