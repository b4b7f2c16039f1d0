#include "results/run_records.hpp"

#include <cmath>
#include <iomanip>

#include "results/schema.hpp"
#include "results/solve_result_json.hpp"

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

nlohmann::ordered_json to_json(const ClosedLoopSummary& s) {
  namespace k = schema::summary;
  nlohmann::ordered_json out = {
      {k::kRmsError, json_number(s.rms_error)},
      {k::kMaxError, json_number(s.max_error)},
      {k::kIntegralAbsError, json_number(s.integral_abs_error)},
      {k::kRmsErrorSettled, json_number(s.rms_error_settled)},
      {k::kMaxErrorSettled, json_number(s.max_error_settled)},
      {k::kMaxBoundViolation, json_number(s.max_bound_violation)},
      {k::kSolveTimeMedian, json_number(s.solve_time_median_s)},
      {k::kSolveTimeP99, json_number(s.solve_time_p99_s)},
      {k::kSolveTimeMax, json_number(s.solve_time_max_s)},
      {k::kDeadlineMisses, s.deadline_misses},
      {k::kNegativeCriterionFraction, json_number(s.negative_criterion_fraction)},
      {k::kLostReferenceAt, json_number(s.lost_reference_at_s)},
      {k::kTotalVariationUM, json_number(s.u_M.total_variation)},
      {k::kTotalVariationUP, json_number(s.u_P.total_variation)},
      {k::kSignChangesUM, s.u_M.sign_changes},
      {k::kSignChangesUP, s.u_P.sign_changes},
      {k::kLongestAlternation, s.longest_alternation_steps},
      {k::kLongestAlternationStart, json_number(s.longest_alternation_start_s)},
      {k::kChatter, s.chatter ? 1 : 0},
      {k::kSuboptimalityMedian, json_number(s.suboptimality_median)},
      {k::kSuboptimalityP95, json_number(s.suboptimality_p95)},
      {k::kSuboptimalityMax, json_number(s.suboptimality_max)},
      {k::kSolveCpuTimeMedian, json_number(s.solve_cpu_time_median_s)},
      {k::kSolveCpuTimeP99, json_number(s.solve_cpu_time_p99_s)},
      {k::kSolveCpuTimeP999, json_number(s.solve_cpu_time_p999_s)},
      {k::kSolveCpuTimeMax, json_number(s.solve_cpu_time_max_s)},
      {k::kMaxIterations, s.max_iterations},
      {k::kBelowReferenceSteps, s.below_reference_steps},
      {k::kClosedLoopCost, json_number(s.cost.total)},
      {k::kCostTracking, json_number(s.cost.terms[0])},
      {k::kCostPressureRate, json_number(s.cost.terms[1])},
      {k::kCostMotor, json_number(s.cost.terms[2])},
      {k::kCostPump, json_number(s.cost.terms[3])},
      {k::kMeanMotorDisplacement, json_number(s.cost.mean_motor_displacement)},
      {k::kMeanPressure, json_number(s.cost.mean_pressure_Pa)},
      {k::kPeakPressure, json_number(s.cost.peak_pressure_Pa)},
      {k::kRmsPressureRate, json_number(s.cost.rms_pressure_rate_Pa_s)},
  };
  nlohmann::ordered_json& e = out[k::kEstimationRmsError];
  for (std::size_t i = 0; i < k::kEstimatedStates.size(); ++i) {
    e[k::kEstimatedStates[i]] = json_number(s.estimation_rms_error[static_cast<int>(i)]);
  }
  return out;
}

nlohmann::ordered_json to_json(const OpenLoopRow& r) {
  namespace k = schema::open_loop;
  return {{k::kInstance, r.instance},
          {"source", r.source},
          {k::kStart, r.start},
          {k::kSamplingTime, r.sampling_time_s},
          {k::kStatus, r.status},
          {k::kSuccess, r.success},
          {k::kClaimedConverged, r.claimed_converged},
          {"cost", json_number(r.cost)},
          {"best_known_cost", json_number(r.best_known_cost)},
          {k::kSuboptimality, json_number(r.suboptimality)},
          {k::kOutcome, r.outcome},
          {"max_bound_violation", json_number(r.max_bound_violation)},
          {"projected_gradient_norm", json_number(r.projected_gradient_norm)},
          {"stationarity", json_number(r.stationarity)},
          {"verified_decrease", json_number(r.verified_decrease)},
          {"iterations", r.iterations},
          {"cost_evaluations", r.cost_evaluations},
          {"gradient_evaluations", r.gradient_evaluations},
          {"hessian_evaluations", r.hessian_evaluations},
          {k::kMedianTime, r.median_time_s},
          {"min_time_s", r.min_time_s},
          {"message", r.message}};
}

}  // namespace hst
