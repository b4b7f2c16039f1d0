#include "results/run_records.hpp"

#include <cmath>
#include <iomanip>
#include <string>
#include <type_traits>
#include <vector>

namespace hst {

namespace {

record::TrajectoryRow to_row(const StepRecord& r) {
  const ExtendedState<double>& e = r.estimate;
  return {.t_s = r.t,
          .reference = r.reference,
          .output = r.output,
          .pump_speed_rad_s = r.pump_speed_rad_s,
          .load_torque_Nm = r.load_torque_Nm,
          .alpha_M = r.state[0],
          .alpha_P = r.state[1],
          .dp_Pa = r.state[2],
          .omega_M_rad_s = r.state[3],
          .est_alpha_M = e[0],
          .est_alpha_P = e[1],
          .est_dp_Pa = e[2],
          .est_omega_M_rad_s = e[3],
          .est_q_U_m3_s = e[4],
          .est_tau_U_Nm = e[5],
          .true_q_U_m3_s = r.true_leakage,
          .true_tau_U_Nm = r.true_torque_disturbance,
          .y_dp_Pa = r.measurement[0],
          .y_omega_M_rad_s = r.measurement[1],
          .u_M = r.input[kUM],
          .u_P = r.input[kUP],
          .solve_status = std::string(to_string(r.solve_status)),
          .iterations = r.iterations,
          .cost = r.cost,
          .solve_time_s = r.solve_time_s,
          .solve_cpu_time_s = r.solve_cpu_time_s,
          .plant_time_s = r.plant_time_s,
          .estimator_time_s = r.estimator_time_s,
          .stability_criterion = r.stability_criterion,
          .optimal_cost = r.optimal_cost,
          .suboptimality = r.suboptimality,
          .target_step_instructions = r.step_instructions,
          .target_solve_instructions = r.solve_instructions,
          .target_longest_iteration_instructions = r.longest_iteration_instructions,
          .target_fixed_instructions = r.fixed_instructions};
}

// Writes each field of a row, comma-separated; a non-finite number is an
// empty field (a missing value). No field holds a comma or a quote.
struct CsvFields {
  std::ostream& out;
  bool first = true;

  template <typename Value>
  void field(const char*, const Value& value) {
    if (!first) out << ',';
    first = false;
    if constexpr (std::is_floating_point_v<Value>) {
      if (std::isfinite(value)) out << value;
    } else {
      out << value;
    }
  }
};

}  // namespace

void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result) {
  const std::vector<std::string> columns = record::field_names<record::TrajectoryRow>();
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n' << std::setprecision(17);
  for (const StepRecord& step : result.steps) {
    record::TrajectoryRow row = to_row(step);
    CsvFields fields{out};
    row.visit_fields(fields);
    out << '\n';
  }
}

record::ClosedLoopSummary to_record(const ClosedLoopSummary& s) {
  const ExtendedState<double>& e = s.estimation_rms_error;
  return {
      .rms_error = s.rms_error,
      .max_error = s.max_error,
      .integral_abs_error = s.integral_abs_error,
      .rms_error_settled = s.rms_error_settled,
      .max_error_settled = s.max_error_settled,
      .max_bound_violation = s.max_bound_violation,
      .solve_time_median_s = s.solve_time_median_s,
      .solve_time_p99_s = s.solve_time_p99_s,
      .solve_time_max_s = s.solve_time_max_s,
      .deadline_misses = s.deadline_misses,
      .negative_criterion_fraction = s.negative_criterion_fraction,
      .lost_reference_at_s = s.lost_reference_at_s,
      .total_variation_u_M = s.u_M.total_variation,
      .total_variation_u_P = s.u_P.total_variation,
      .sign_changes_u_M = s.u_M.sign_changes,
      .sign_changes_u_P = s.u_P.sign_changes,
      .longest_alternation_steps = s.longest_alternation_steps,
      .longest_alternation_start_s = s.longest_alternation_start_s,
      .chatter = s.chatter ? 1 : 0,
      .suboptimality_median = s.suboptimality_median,
      .suboptimality_p95 = s.suboptimality_p95,
      .suboptimality_max = s.suboptimality_max,
      .solve_cpu_time_median_s = s.solve_cpu_time_median_s,
      .solve_cpu_time_p99_s = s.solve_cpu_time_p99_s,
      .solve_cpu_time_p999_s = s.solve_cpu_time_p999_s,
      .solve_cpu_time_max_s = s.solve_cpu_time_max_s,
      .max_iterations = s.max_iterations,
      .below_reference_steps = s.below_reference_steps,
      .closed_loop_cost = s.cost.total,
      .closed_loop_cost_tracking = s.cost.terms[0],
      .closed_loop_cost_pressure_rate = s.cost.terms[1],
      .closed_loop_cost_motor = s.cost.terms[2],
      .closed_loop_cost_pump = s.cost.terms[3],
      .mean_motor_displacement_settled = s.cost.mean_motor_displacement,
      .mean_pressure_settled_Pa = s.cost.mean_pressure_Pa,
      .peak_pressure_settled_Pa = s.cost.peak_pressure_Pa,
      .rms_pressure_rate_settled_Pa_s = s.cost.rms_pressure_rate_Pa_s,
      .estimation_rms_error = {.alpha_M = e[0],
                               .alpha_P = e[1],
                               .dp_Pa = e[2],
                               .omega_M_rad_s = e[3],
                               .q_U_m3_s = e[4],
                               .tau_U_Nm = e[5]},
      .target = s.target,
  };
}

}  // namespace hst
