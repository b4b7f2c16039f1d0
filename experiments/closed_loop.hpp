// The estimator-based NMPC loop of Fig. 7, made repeatable: per sampling
// step the UKF estimate and the reference define the OCP, the solver's first
// input goes to the CVODE plant for Ts, the noisy measurement updates the
// UKF. Every step is recorded; a solver or integrator failure ends the run
// as a status with the data up to that point.
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/controller.hpp"
#include "experiments/run_status.hpp"
#include "experiments/scenario.hpp"
#include "experiments/step_optimum.hpp"

namespace hst {

struct StepRecord {
  double t;
  double reference;
  double pump_speed_rad_s, load_torque_Nm;
  double output;  // omega_M or the hydraulic torque, as the objective tracks
  State<double> state;
  ExtendedState<double> estimate;
  double true_leakage, true_torque_disturbance;
  Eigen::Vector2d measurement;
  Input<double> input;
  SolveStatus solve_status;
  int iterations;
  double cost;
  double solve_time_s;
  double solve_cpu_time_s;     // the solving thread's CPU time (SolveResult)
  double plant_time_s;         // CVODE over the interval
  double estimator_time_s;     // the UKF correction at the step's start (0 at the first)
  double stability_criterion;  // eq. 18 along the optimal prediction
  double optimal_cost;         // J* of this step's OCP (step_optimum.hpp), NaN if none verified
  double suboptimality;        // (cost - J*) / max(|J*|, 1e-12)
  // On a target (processor in the loop): instructions of the whole step
  // and of its solve alone; NaN on the host.
  double step_instructions = std::nan("");
  double solve_instructions = std::nan("");
  double longest_iteration_instructions = std::nan("");  // of the step's solve
  double fixed_instructions = std::nan("");              // the step less its iterations
};

struct ClosedLoopResult {
  std::vector<StepRecord> steps;
  RunStatus status = RunStatus::kOk;  // or a failure, or kLostReference
  std::string message;
  int solver_failures = 0;     // steps whose solve was not a success
  int unusable_solutions = 0;  // steps whose solution was not finite: the input was held
  std::string first_failure;   // status and message of the first unsuccessful solve
  std::optional<double> lost_reference_at_s;  // the scenario's tracking-loss criterion met
  // A controller on a target: its stated clock and iteration cap (the
  // worst-case bound's), NaN and 0 on the host.
  double target_clock_hz = std::nan("");
  int target_iteration_cap = 0;
  struct Footprint {
    double flash_bytes = std::nan("");       // text + data
    double static_ram_bytes = std::nan("");  // data + bss
    double storage_bytes = std::nan("");     // the heap after the set-up: the kernel's storage
    double peak_stack_bytes = std::nan("");
  } target_footprint;
  // Cycles a target instruction (embedded/host/cycle_model.hpp), from the
  // executed mix of the run's first steps: outside the solve's iterations
  // and in them, nominal and pessimistic. NaN when not measured.
  struct CyclesPerInstruction {
    double fixed = std::nan(""), iterations = std::nan("");
  } target_cpi, target_cpi_pessimistic;
  int target_mix_steps = 0;
};

struct ClosedLoopHooks {
  // When it becomes true the run ends before the next step, status kCancelled.
  const std::atomic<bool>* stop = nullptr;
  // Sees each step's OCP and the warm start handed to the solver (harvesting).
  std::function<void(int step, const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm)> on_ocp;
};

// What a step measured beside its solve.
struct StepCounts {
  double estimator_time_s = 0.0;  // the UKF's correction, on the host
  double step_instructions = std::nan("");
  double solve_instructions = std::nan("");
  double longest_iteration_instructions = std::nan("");
  double fixed_instructions = std::nan("");
};

// The controller's side of the loop: the control kernel on the host, or
// the link to it on a target (embedded/host/pil_run.hpp).
class LoopController {
 public:
  virtual ~LoopController() = default;
  // Step k: the estimator corrected by y (none at k = 0), then the problem
  // at pump speed omega_P and the reference window solved. False when the
  // estimate is not finite (nothing solved).
  virtual bool step(int k, const Eigen::Vector2d* y, double omega_P,
                    const Eigen::VectorXd& window) = 0;
  virtual const ExtendedState<double>& estimate() const = 0;
  virtual const Input<double>& input() const = 0;  // to hold over the next Ts
  virtual const SolveResult& solved() const = 0;
  virtual const Ocp& problem() const = 0;                           // the step's
  virtual const std::optional<Eigen::VectorXd>& start() const = 0;  // the warm start given
  virtual const StepCounts& counts() const = 0;
};

// The scenario's estimator with the controller's discretisation unless it sets its own.
UkfOptions estimator_options(const Scenario& scenario, const Controller& controller);

// `seed` drives the sensor noise. The controller runs on the host, through
// the control kernel around `solver`.
ClosedLoopResult run_closed_loop(const Scenario& scenario, const Controller& controller,
                                 unsigned seed, Solver& solver, const ClosedLoopHooks& hooks = {});
// The same loop with `side` as the controller.
ClosedLoopResult run_closed_loop(const Scenario& scenario, const Controller& controller,
                                 unsigned seed, LoopController& side,
                                 const ClosedLoopHooks& hooks = {});

}  // namespace hst
