// What the results folder summarises: a closed-loop run's metrics, and the
// open-loop comparison per solver and tolerance profile (qpbenchmark's idea):
// success rate, shifted geometric mean of time, and the time ratios of
// Dolan-More performance profiles.
#pragma once

#include <array>
#include <vector>

#include "experiments/closed_loop.hpp"
#include "results/records.hpp"
#include "results/worst_case_bound.hpp"

namespace hst {

struct InputQuality {
  double total_variation;
  int sign_changes;
  int longest_alternation_steps;
  int longest_alternation_start;  // the index its first increment starts from; -1: none
};

// One input's sequence, in order.
InputQuality input_quality(const std::vector<double>& u);

// The closed-loop cost (docs/results.md): judging_cost(scenario)'s stage
// cost V (eq. 10 / 29-30) at every step's true plant state and reference,
// summed over the run, with its four terms; and the rig after settling.
struct ClosedLoopCost {
  double total = 0.0;
  std::array<double, 4> terms{};         // tracking, pressure rate, motor angle, pump angle
  double mean_motor_displacement = 0.0;  // alpha_M after the settling time
  double mean_pressure_Pa = 0.0, peak_pressure_Pa = 0.0;  // of dp; peak of |dp|
  double rms_pressure_rate_Pa_s = 0.0;
};

ClosedLoopCost closed_loop_cost(const std::vector<StepRecord>& steps, const Scenario& scenario);

// A settled step counts as below the reference J* when its relative
// suboptimality is below -kBelowReference: J* then was no optimum.
inline constexpr double kBelowReference = 1e-8;

struct ClosedLoopSummary {
  double rms_error, max_error, integral_abs_error;  // whole run
  double rms_error_settled, max_error_settled;      // after the settling time
  double max_bound_violation;
  double solve_time_median_s, solve_time_p99_s, solve_time_max_s;
  // The solving thread's CPU time per step (SolveResult::solve_cpu_time_s).
  double solve_cpu_time_median_s, solve_cpu_time_p99_s, solve_cpu_time_p999_s, solve_cpu_time_max_s;
  int max_iterations;
  int deadline_misses;  // solves slower than the controller's deadline_s()
  double negative_criterion_fraction;
  double lost_reference_at_s;  // when the tracking-loss criterion was met; NaN: never
  // Input quality after the settling time (schema.hpp: the definitions).
  InputQuality u_M, u_P;
  int longest_alternation_steps;       // of either input
  double longest_alternation_start_s;  // when it starts; NaN: no large increment
  bool chatter;
  // Of the steps after the settling time whose suboptimality is known.
  double suboptimality_median, suboptimality_p95, suboptimality_max;
  int below_reference_steps;
  ClosedLoopCost cost;
  // RMS of estimate - truth: alpha_M, alpha_P, dp (Pa), omega_M, q_U, tau_U.
  ExtendedState<double> estimation_rms_error;
  record::TargetSteps target;  // NaN on the host
};

// The target figures of a run whose controller ran on a target, over its
// steps; every figure NaN on the host.
record::TargetSteps summarise_target(const ClosedLoopResult& result, double sampling_time_s);

ClosedLoopSummary summarise(const ClosedLoopResult& result, const Scenario& scenario,
                            const Controller& controller);

// The shifted geometric mean exp(mean(log(t + shift))) - shift: the shift
// keeps times far below it from dominating.
double shifted_geometric_mean(const std::vector<double>& times, double shift);

}  // namespace hst
