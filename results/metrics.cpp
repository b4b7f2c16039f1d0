#include "results/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst {

InputQuality input_quality(const std::vector<double>& u) {
  InputQuality q{};
  q.longest_alternation_start = -1;
  int previous_sign = 0, alternation = 0, previous_large_sign = 0, alternation_start = -1;
  for (std::size_t k = 1; k < u.size(); ++k) {
    const double increment = u[k] - u[k - 1];
    q.total_variation += std::abs(increment);
    const int sign = increment > 0.0 ? 1 : -1;
    if (std::abs(increment) >= schema::summary::kStillIncrement) {
      q.sign_changes += previous_sign != 0 && sign != previous_sign;
      previous_sign = sign;
    }
    if (std::abs(increment) < schema::summary::kChatterIncrement) {
      alternation = 0;
      previous_large_sign = 0;
      continue;
    }
    if (sign == -previous_large_sign) {
      ++alternation;
    } else {
      alternation = 1;
      alternation_start = static_cast<int>(k - 1);
    }
    previous_large_sign = sign;
    if (alternation > q.longest_alternation_steps) {
      q.longest_alternation_steps = alternation;
      q.longest_alternation_start = alternation_start;
    }
  }
  return q;
}

ClosedLoopCost closed_loop_cost(const std::vector<StepRecord>& steps, const Scenario& scenario) {
  const CostOptions judging = judging_cost(scenario);
  const ModelCoefficients plant(scenario.plant_parameters);
  ClosedLoopCost c;
  const CostWeights& w = judging.weights;
  const std::array<double, 4> weight{w.w1, w.w2, w.w3, w.w4};
  double settled = 0.0, rate_squares = 0.0;
  for (const StepRecord& r : steps) {
    const Displacements<double> d = displacements(plant, r.state);
    const Exogenous e{r.pump_speed_rad_s, r.true_leakage, r.true_torque_disturbance};
    const std::array<double, 4> error = stage_errors(judging, plant, e, r.state, d, r.reference);
    for (int i = 0; i < 4; ++i) c.terms[i] += weight[i] * error[i] * error[i];
    if (r.t < scenario.settling_time_s) continue;
    ++settled;
    c.mean_motor_displacement += r.state[kAlphaM];
    c.mean_pressure_Pa += r.state[kPressure];
    c.peak_pressure_Pa = std::max(c.peak_pressure_Pa, std::abs(r.state[kPressure]));
    const double rate = pressure_rate(plant, r.state, d, e.omega_P, e.q_U);
    rate_squares += rate * rate;
  }
  c.total = c.terms[0] + c.terms[1] + c.terms[2] + c.terms[3];
  const double nan = std::nan("");
  c.mean_motor_displacement = settled > 0 ? c.mean_motor_displacement / settled : nan;
  c.mean_pressure_Pa = settled > 0 ? c.mean_pressure_Pa / settled : nan;
  c.rms_pressure_rate_Pa_s = settled > 0 ? std::sqrt(rate_squares / settled) : nan;
  return c;
}

namespace {

void summarise_solves(const std::vector<StepRecord>& steps, double settling_time_s,
                      ClosedLoopSummary& s) {
  std::vector<double> cpu;
  s.max_iterations = 0;
  s.below_reference_steps = 0;
  for (const StepRecord& r : steps) {
    cpu.push_back(r.solve_cpu_time_s);
    s.max_iterations = std::max(s.max_iterations, r.iterations);
    s.below_reference_steps += r.t >= settling_time_s && r.suboptimality < -kBelowReference;
  }
  std::sort(cpu.begin(), cpu.end());
  s.solve_cpu_time_median_s = stats::quantile_of_sorted(cpu, 0.5);
  s.solve_cpu_time_p99_s = stats::quantile_of_sorted(cpu, 0.99);
  s.solve_cpu_time_p999_s = stats::quantile_of_sorted(cpu, 0.999);
  s.solve_cpu_time_max_s = stats::quantile_of_sorted(cpu, 1.0);
}

}  // namespace

ClosedLoopSummary summarise(const ClosedLoopResult& result, const Scenario& scenario,
                            const Controller& controller) {
  const double eps_M = controller.ocp.parameters.eps_M;
  const double deadline = controller.deadline_s();
  ExtendedState<double> squared_estimation_error = ExtendedState<double>::Zero();
  ClosedLoopSummary s{};
  double sum_sq = 0.0, sum_sq_settled = 0.0;
  int settled = 0;
  std::vector<double> times;
  int negative = 0, criteria = 0;
  std::vector<double> settled_u_M, settled_u_P, settled_t, suboptimality;
  const double Ts = result.steps.size() > 1 ? result.steps[1].t - result.steps[0].t : 0.0;
  for (const StepRecord& r : result.steps) {
    const double e = std::abs(r.reference - r.output);
    sum_sq += e * e;
    s.max_error = std::max(s.max_error, e);
    s.integral_abs_error += e * Ts;
    if (r.t >= scenario.settling_time_s) {
      sum_sq_settled += e * e;
      s.max_error_settled = std::max(s.max_error_settled, e);
      ++settled;
      settled_t.push_back(r.t);
      settled_u_M.push_back(r.input[kUM]);
      settled_u_P.push_back(r.input[kUP]);
      if (std::isfinite(r.suboptimality)) suboptimality.push_back(r.suboptimality);
    }
    const double violation = std::max(
        {0.0, r.input[kUM] - 1.0, r.input[kUP] - 1.0, -1.0 - r.input[kUP], eps_M - r.input[kUM]});
    s.max_bound_violation = std::max(s.max_bound_violation, violation);
    times.push_back(r.solve_time_s);
    s.deadline_misses += r.solve_time_s > deadline;
    ExtendedState<double> truth;
    truth << r.state, r.true_leakage, r.true_torque_disturbance;
    squared_estimation_error += (r.estimate - truth).array().square().matrix();
    if (std::isfinite(r.stability_criterion)) {
      ++criteria;
      negative += r.stability_criterion < 0.0;
    }
  }
  const auto n = static_cast<double>(result.steps.size());
  s.rms_error = n > 0 ? std::sqrt(sum_sq / n) : std::nan("");
  s.estimation_rms_error = (squared_estimation_error / n).cwiseSqrt();
  s.rms_error_settled = settled > 0 ? std::sqrt(sum_sq_settled / settled) : std::nan("");
  std::sort(times.begin(), times.end());
  s.solve_time_median_s = stats::quantile_of_sorted(times, 0.5);
  s.solve_time_p99_s = stats::quantile_of_sorted(times, 0.99);
  s.solve_time_max_s = stats::quantile_of_sorted(times, 1.0);
  std::sort(suboptimality.begin(), suboptimality.end());
  s.suboptimality_median = stats::quantile_of_sorted(suboptimality, 0.5);
  s.suboptimality_p95 = stats::quantile_of_sorted(suboptimality, 0.95);
  s.suboptimality_max = stats::quantile_of_sorted(suboptimality, 1.0);
  s.negative_criterion_fraction = criteria > 0 ? static_cast<double>(negative) / criteria : 0.0;
  s.lost_reference_at_s = result.lost_reference_at_s.value_or(std::nan(""));
  s.u_M = input_quality(settled_u_M);
  s.u_P = input_quality(settled_u_P);
  const InputQuality& longer =
      s.u_M.longest_alternation_steps >= s.u_P.longest_alternation_steps ? s.u_M : s.u_P;
  s.longest_alternation_steps = longer.longest_alternation_steps;
  s.longest_alternation_start_s = longer.longest_alternation_start >= 0
                                      ? settled_t[longer.longest_alternation_start]
                                      : std::nan("");
  s.chatter = s.longest_alternation_steps >= schema::summary::kChatterSteps;
  summarise_solves(result.steps, scenario.settling_time_s, s);
  s.cost = closed_loop_cost(result.steps, scenario);
  s.target = summarise_target(result, controller.ocp.sampling_time_s);
  return s;
}

record::TargetSteps summarise_target(const ClosedLoopResult& result, double sampling_time_s) {
  record::TargetSteps t;
  struct AllNan {
    void field(const char*, double& value) { value = std::nan(""); }
  } all_nan;
  t.visit_fields(all_nan);
  if (!std::isfinite(result.target_clock_hz)) return t;
  std::vector<double> steps, shares;
  double fixed_max = 0.0, longest = 0.0, capped = 0.0;
  for (const StepRecord& r : result.steps) {
    if (!std::isfinite(r.step_instructions)) continue;  // no solve: the estimate was not finite
    steps.push_back(r.step_instructions);
    shares.push_back(r.solve_instructions / r.step_instructions);
    fixed_max = std::max(fixed_max, r.fixed_instructions);
    longest = std::max(longest, r.longest_iteration_instructions);
    capped +=
        r.solve_status == SolveStatus::kIterationLimit || r.solve_status == SolveStatus::kTimeLimit;
  }
  std::sort(steps.begin(), steps.end());
  std::sort(shares.begin(), shares.end());
  t.clock_hz = result.target_clock_hz;
  t.sampling_time_s = sampling_time_s;
  t.step_instructions_median = stats::quantile_of_sorted(steps, 0.5);
  t.step_instructions_p999 = stats::quantile_of_sorted(steps, 0.999);
  t.step_instructions_max = stats::quantile_of_sorted(steps, 1.0);
  t.solve_share_median = stats::quantile_of_sorted(shares, 0.5);
  t.fixed_instructions_max = fixed_max;
  t.longest_iteration_instructions = longest;
  t.iteration_cap = result.target_iteration_cap;
  t.bound_instructions = worst_case_bound(fixed_max, result.target_iteration_cap, longest);
  t.mix_steps = result.target_mix_steps;
  const auto& cpi = result.target_cpi;
  const auto& pessimistic = result.target_cpi_pessimistic;
  t.cpi_fixed = cpi.fixed;
  t.cpi_iterations = cpi.iterations;
  t.cpi_fixed_pessimistic = pessimistic.fixed;
  t.cpi_iterations_pessimistic = pessimistic.iterations;
  const int cap = result.target_iteration_cap;
  t.bound_cycles = worst_case_bound(fixed_max * cpi.fixed, cap, longest * cpi.iterations);
  t.bound_cycles_pessimistic =
      worst_case_bound(fixed_max * pessimistic.fixed, cap, longest * pessimistic.iterations);
  t.bound_share_of_ts = t.bound_cycles_pessimistic / t.clock_hz / sampling_time_s;
  t.capped_steps = capped;
  const ClosedLoopResult::Footprint& f = result.target_footprint;
  t.flash_bytes = f.flash_bytes;
  t.static_ram_bytes = f.static_ram_bytes;
  t.storage_bytes = f.storage_bytes;
  t.peak_stack_bytes = f.peak_stack_bytes;
  t.ram_bytes = f.static_ram_bytes + f.storage_bytes + f.peak_stack_bytes;
  return t;
}

double shifted_geometric_mean(const std::vector<double>& times, double shift) {
  if (times.empty()) return std::nan("");
  double sum = 0.0;
  for (double t : times) sum += std::log(t + shift);
  return std::exp(sum / static_cast<double>(times.size())) - shift;
}

}  // namespace hst
