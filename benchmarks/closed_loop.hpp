// The estimator-based NMPC loop of Fig. 7, made repeatable: per sampling
// step the UKF estimate and the reference define the OCP, the solver's first
// input goes to the CVODE plant for Ts, the noisy measurement updates the
// UKF. Every step is recorded; a solver or integrator failure ends the run
// as a status with the data up to that point.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "core/ocp.hpp"
#include "core/reference.hpp"
#include "core/ukf.hpp"
#include "plant/cvode_plant.hpp"
#include "solvers/solver.hpp"

namespace hst {

struct ClosedLoopConfig {
  OcpDefinition controller;  // model parameters, cost, N, Ts, discretisation (x0, reference unused)
  bool warm_start = true;    // hand the solver the shifted previous solution
  SolveBudget budget;
  HstParameters plant_parameters = rostock_like();
  PlantDisturbances disturbances;
  CvodeOptions integrator;
  State<double> plant_x0 = State<double>(1.0, 0.0, 0.0, 0.0);
  UkfOptions estimator;
  ExtendedState<double> estimate_x0 = ExtendedState<double>::Zero();
  double sigma_dp_Pa = 3e4;        // sensor noise
  double sigma_omega_rad_s = 0.1;  // sensor noise
  unsigned seed = 1;
  double duration_s = 10.0;
  double settling_time_s = 2.0;  // summary errors also after this
};

struct StepRecord {
  double t;
  double reference;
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
  double plant_time_s;         // CVODE over the interval
  double estimator_time_s;     // the UKF update after it
  double stability_criterion;  // eq. 18 along the optimal prediction
};

struct ClosedLoopResult {
  std::vector<StepRecord> steps;
  std::string status = "ok";  // or the plant's failure
  std::string message;
  int solver_failures = 0;  // steps whose solve was not a success
};

ClosedLoopResult run_closed_loop(const ClosedLoopConfig& config, const Reference& reference,
                                 Solver& solver);

struct ClosedLoopSummary {
  double rms_error, max_error, integral_abs_error;  // whole run
  double rms_error_settled, max_error_settled;      // after the settling time
  double max_bound_violation;
  double solve_time_median_s, solve_time_p99_s, solve_time_max_s;
  double negative_criterion_fraction;
};

ClosedLoopSummary summarise(const ClosedLoopResult& result, const ClosedLoopConfig& config);

}  // namespace hst
