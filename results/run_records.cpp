#include "results/run_records.hpp"

#include <cmath>
#include <iomanip>

#include "results/schema.hpp"

namespace hst {

void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result) {
  for (std::size_t i = 0; i < schema::trajectory::kColumns.size(); ++i) {
    out << (i ? "," : "") << schema::trajectory::kColumns[i];
  }
  out << '\n';
  out << std::setprecision(17);
  const auto field = [&](double v) -> std::ostream& {
    if (std::isfinite(v)) out << v;  // an empty field is a missing value
    return out << ',';
  };
  for (const StepRecord& r : result.steps) {
    for (double v : {r.t, r.reference, r.output, r.pump_speed_rad_s, r.load_torque_Nm}) field(v);
    for (int i = 0; i < 4; ++i) field(r.state[i]);
    for (int i = 0; i < 6; ++i) field(r.estimate[i]);
    for (double v : {r.true_leakage, r.true_torque_disturbance, r.measurement[0], r.measurement[1],
                     r.input[kUM], r.input[kUP]}) {
      field(v);
    }
    out << to_string(r.solve_status) << ',' << r.iterations << ',';
    for (double v : {r.cost, r.solve_time_s, r.solve_cpu_time_s, r.plant_time_s, r.estimator_time_s}) {
      field(v);
    }
    for (double v : {r.stability_criterion, r.optimal_cost}) field(v);
    if (std::isfinite(r.suboptimality)) out << r.suboptimality;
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
  };
}

}  // namespace hst
