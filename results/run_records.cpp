#include "results/run_records.hpp"

#include <cmath>
#include <iomanip>

#include "results/solve_result_json.hpp"

namespace hst {

void write_trajectory_csv(std::ostream& out, const ClosedLoopResult& result) {
  out << "t_s,reference,output,pump_speed_rad_s,load_torque_Nm,"
         "alpha_M,alpha_P,dp_Pa,omega_M_rad_s,"
         "est_alpha_M,est_alpha_P,est_dp_Pa,est_omega_M_rad_s,est_q_U_m3_s,est_tau_U_Nm,"
         "true_q_U_m3_s,true_tau_U_Nm,y_dp_Pa,y_omega_M_rad_s,u_M,u_P,"
         "solve_status,iterations,cost,solve_time_s,plant_time_s,estimator_time_s,"
         "stability_criterion\n";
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
    for (double v : {r.cost, r.solve_time_s, r.plant_time_s, r.estimator_time_s}) field(v);
    if (std::isfinite(r.stability_criterion)) out << r.stability_criterion;
    out << '\n';
  }
}

nlohmann::ordered_json to_json(const ClosedLoopSummary& s) {
  const ExtendedState<double>& e = s.estimation_rms_error;
  return {
      {"rms_error", json_number(s.rms_error)},
      {"max_error", json_number(s.max_error)},
      {"integral_abs_error", json_number(s.integral_abs_error)},
      {"rms_error_settled", json_number(s.rms_error_settled)},
      {"max_error_settled", json_number(s.max_error_settled)},
      {"max_bound_violation", json_number(s.max_bound_violation)},
      {"solve_time_median_s", json_number(s.solve_time_median_s)},
      {"solve_time_p99_s", json_number(s.solve_time_p99_s)},
      {"solve_time_max_s", json_number(s.solve_time_max_s)},
      {"deadline_misses", s.deadline_misses},
      {"negative_criterion_fraction", json_number(s.negative_criterion_fraction)},
      {"estimation_rms_error",
       {{"alpha_M", json_number(e[0])},
        {"alpha_P", json_number(e[1])},
        {"dp_Pa", json_number(e[2])},
        {"omega_M_rad_s", json_number(e[3])},
        {"q_U_m3_s", json_number(e[4])},
        {"tau_U_Nm", json_number(e[5])}}},
  };
}

nlohmann::ordered_json to_json(const OpenLoopRow& r) {
  return {{"instance", r.instance},
          {"source", r.source},
          {"start", r.start},
          {"sampling_time_s", r.sampling_time_s},
          {"status", r.status},
          {"success", r.success},
          {"cost", json_number(r.cost)},
          {"best_known_cost", json_number(r.best_known_cost)},
          {"suboptimality", json_number(r.suboptimality)},
          {"max_bound_violation", json_number(r.max_bound_violation)},
          {"projected_gradient_norm", json_number(r.projected_gradient_norm)},
          {"iterations", r.iterations},
          {"cost_evaluations", r.cost_evaluations},
          {"gradient_evaluations", r.gradient_evaluations},
          {"hessian_evaluations", r.hessian_evaluations},
          {"median_time_s", r.median_time_s},
          {"min_time_s", r.min_time_s},
          {"message", r.message}};
}

}  // namespace hst
