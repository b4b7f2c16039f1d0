// The estimator-based NMPC loop of Fig. 7, made repeatable: per sampling
// step the UKF estimate and the reference define the OCP, the solver's first
// input goes to the CVODE plant for Ts, the noisy measurement updates the
// UKF. Every step is recorded; a solver or integrator failure ends the run
// as a status with the data up to that point.
#pragma once

#include <atomic>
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
};

struct ClosedLoopResult {
  std::vector<StepRecord> steps;
  RunStatus status = RunStatus::kOk;  // or a failure, or kLostReference
  std::string message;
  int solver_failures = 0;     // steps whose solve was not a success
  int unusable_solutions = 0;  // steps whose solution was not finite: the input was held
  std::string first_failure;   // status and message of the first unsuccessful solve
  std::optional<double> lost_reference_at_s;  // the scenario's tracking-loss criterion met
};

struct ClosedLoopHooks {
  // When it becomes true the run ends before the next step, status kCancelled.
  const std::atomic<bool>* stop = nullptr;
  // Sees each step's OCP and the warm start handed to the solver (harvesting).
  std::function<void(int step, const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm)> on_ocp;
};

// `seed` drives the sensor noise.
ClosedLoopResult run_closed_loop(const Scenario& scenario, const Controller& controller,
                                 unsigned seed, Solver& solver, const ClosedLoopHooks& hooks = {});

}  // namespace hst
