// The records of the results folder, each defined once (docs/results.md):
// a plain struct whose visit_fields lists every field by the name it has
// in the file. The JSON writer and reader (record_json.hpp) are visitors
// over that list, and a CSV file is the store's to_csv on the JSON rows, so
// a field is written, read and named from one line. Header-only and dependent on
// nothing of hstbench, so that the report and embedded/host share it.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace hst::record {

// The libraries a build links, by their own version strings.
struct LibraryVersions {
  std::string ipopt, nlopt, sundials, ceres, eigen;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("ipopt", ipopt);
    v.field("nlopt", nlopt);
    v.field("sundials", sundials);
    v.field("ceres", ceres);
    v.field("eigen", eigen);
  }
};

// What identifies the binary: a campaign resumed or merged across two of
// them would mix the results of two programs.
struct BuildProvenance {
  std::string git_commit, build_type, compiler;
  LibraryVersions versions;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("git_commit", git_commit);
    v.field("build_type", build_type);
    v.field("compiler", compiler);
    v.field("versions", versions);
  }
};

struct Machine {
  std::string host, cpu_model;
  int cores = 0;
  double load_average_1min = std::nan("");  // NaN where the system gives none

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("host", host);
    v.field("cpu_model", cpu_model);
    v.field("cores", cores);
    v.field("load_average_1min", load_average_1min);
  }
};

// The manifest's provenance (and each resume's): the build's fields at the
// top level, then the machine and the date.
struct Provenance {
  BuildProvenance build;
  Machine machine;
  std::string date;  // UTC, ISO 8601

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    build.visit_fields(v);
    v.field("machine", machine);
    v.field("date", date);
  }
};

namespace detail {
struct FieldNames {
  std::vector<std::string> names;
  template <typename Value>
  void field(const char* key, Value&) {
    names.emplace_back(key);
  }
};
}  // namespace detail

// The names a record's fields have in its files, in order.
template <typename Record>
std::vector<std::string> field_names() {
  Record record{};
  detail::FieldNames names;
  record.visit_fields(names);
  return names.names;
}

// The RMS of estimate - truth over a closed-loop run, per extended state.
struct EstimationRmsError {
  double alpha_M = 0, alpha_P = 0, dp_Pa = 0, omega_M_rad_s = 0, q_U_m3_s = 0, tau_U_Nm = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("alpha_M", alpha_M);
    v.field("alpha_P", alpha_P);
    v.field("dp_Pa", dp_Pa);
    v.field("omega_M_rad_s", omega_M_rad_s);
    v.field("q_U_m3_s", q_U_m3_s);
    v.field("tau_U_Nm", tau_U_Nm);
  }
};

// A controller on a target (processor in the loop; null on the host): its
// steps' instructions, and the worst case as a bound: the largest fixed
// part of a step (all but its solve's iterations) plus the iteration cap
// times the longest iteration measured in the run (docs/embedded.md).
struct TargetSteps {
  double clock_hz = 0;  // the stated clock of the time figures
  double sampling_time_s = 0;
  double step_instructions_median = 0, step_instructions_p999 = 0, step_instructions_max = 0;
  double solve_share_median = 0;  // of a step's instructions, its solve's
  double fixed_instructions_max = 0, longest_iteration_instructions = 0;
  double iteration_cap = 0;
  double bound_instructions = 0;
  // Cycles an instruction from the mix of the first mix_steps steps
  // (embedded/host/cycle_model.hpp), outside the iterations and in them,
  // nominal and pessimistic; the bound in cycles by each. NaN in a run that
  // measured no mix (the report takes its controller's from the run that did).
  double mix_steps = 0;
  double cpi_fixed = 0, cpi_iterations = 0, cpi_fixed_pessimistic = 0,
         cpi_iterations_pessimistic = 0;
  double bound_cycles = 0, bound_cycles_pessimistic = 0;
  double bound_share_of_ts = 0;  // the pessimistic bound's time at clock_hz over Ts: fits at <= 0.5
  double capped_steps = 0;       // solves the cap or the deadline stopped
  // The configuration's own firmware: flash (text + data), and RAM as
  // static data + the kernel's storage (allocated at the set-up) + the peak stack.
  double flash_bytes = 0, static_ram_bytes = 0, storage_bytes = 0, peak_stack_bytes = 0;
  double ram_bytes = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("clock_hz", clock_hz);
    v.field("sampling_time_s", sampling_time_s);
    v.field("step_instructions_median", step_instructions_median);
    v.field("step_instructions_p999", step_instructions_p999);
    v.field("step_instructions_max", step_instructions_max);
    v.field("solve_share_median", solve_share_median);
    v.field("fixed_instructions_max", fixed_instructions_max);
    v.field("longest_iteration_instructions", longest_iteration_instructions);
    v.field("iteration_cap", iteration_cap);
    v.field("bound_instructions", bound_instructions);
    v.field("mix_steps", mix_steps);
    v.field("cpi_fixed", cpi_fixed);
    v.field("cpi_iterations", cpi_iterations);
    v.field("cpi_fixed_pessimistic", cpi_fixed_pessimistic);
    v.field("cpi_iterations_pessimistic", cpi_iterations_pessimistic);
    v.field("bound_cycles", bound_cycles);
    v.field("bound_cycles_pessimistic", bound_cycles_pessimistic);
    v.field("bound_share_of_ts", bound_share_of_ts);
    v.field("capped_steps", capped_steps);
    v.field("flash_bytes", flash_bytes);
    v.field("static_ram_bytes", static_ram_bytes);
    v.field("storage_bytes", storage_bytes);
    v.field("peak_stack_bytes", peak_stack_bytes);
    v.field("ram_bytes", ram_bytes);
  }
};

// The `summary` of runs/cl-<id>.json, and the same columns of summary.csv
// (docs/results.md defines each). NaN is written as null: a metric with no
// value, such as lost_reference_at_s of a run that never lost it.
struct ClosedLoopSummary {
  double rms_error = 0, max_error = 0, integral_abs_error = 0;  // the whole run
  double rms_error_settled = 0, max_error_settled = 0;          // after the settling time
  double max_bound_violation = 0;
  double solve_time_median_s = 0, solve_time_p99_s = 0, solve_time_max_s = 0;
  int deadline_misses = 0;
  double negative_criterion_fraction = 0;
  double lost_reference_at_s = 0;
  // The applied inputs after the settling time (schema.hpp: the definitions).
  double total_variation_u_M = 0, total_variation_u_P = 0;
  int sign_changes_u_M = 0, sign_changes_u_P = 0;
  int longest_alternation_steps = 0;
  double longest_alternation_start_s = 0;
  int chatter = 0;  // 1 or 0
  double suboptimality_median = 0, suboptimality_p95 = 0, suboptimality_max = 0;
  double solve_cpu_time_median_s = 0, solve_cpu_time_p99_s = 0, solve_cpu_time_p999_s = 0,
         solve_cpu_time_max_s = 0;
  int max_iterations = 0;
  int below_reference_steps = 0;
  // The closed-loop cost and its four terms, and the rig after the settling time.
  double closed_loop_cost = 0, closed_loop_cost_tracking = 0, closed_loop_cost_pressure_rate = 0,
         closed_loop_cost_motor = 0, closed_loop_cost_pump = 0;
  double mean_motor_displacement_settled = 0, mean_pressure_settled_Pa = 0,
         peak_pressure_settled_Pa = 0, rms_pressure_rate_settled_Pa_s = 0;
  EstimationRmsError estimation_rms_error;
  TargetSteps target;

  // The CPU-time figure, or the wall-time one for a folder written before
  // CPU times were recorded.
  static double cpu_or_wall(double cpu, double wall) { return std::isfinite(cpu) ? cpu : wall; }

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("rms_error", rms_error);
    v.field("max_error", max_error);
    v.field("integral_abs_error", integral_abs_error);
    v.field("rms_error_settled", rms_error_settled);
    v.field("max_error_settled", max_error_settled);
    v.field("max_bound_violation", max_bound_violation);
    v.field("solve_time_median_s", solve_time_median_s);
    v.field("solve_time_p99_s", solve_time_p99_s);
    v.field("solve_time_max_s", solve_time_max_s);
    v.field("deadline_misses", deadline_misses);
    v.field("negative_criterion_fraction", negative_criterion_fraction);
    v.field("lost_reference_at_s", lost_reference_at_s);
    v.field("total_variation_u_M", total_variation_u_M);
    v.field("total_variation_u_P", total_variation_u_P);
    v.field("sign_changes_u_M", sign_changes_u_M);
    v.field("sign_changes_u_P", sign_changes_u_P);
    v.field("longest_alternation_steps", longest_alternation_steps);
    v.field("longest_alternation_start_s", longest_alternation_start_s);
    v.field("chatter", chatter);
    v.field("suboptimality_median", suboptimality_median);
    v.field("suboptimality_p95", suboptimality_p95);
    v.field("suboptimality_max", suboptimality_max);
    v.field("solve_cpu_time_median_s", solve_cpu_time_median_s);
    v.field("solve_cpu_time_p99_s", solve_cpu_time_p99_s);
    v.field("solve_cpu_time_p999_s", solve_cpu_time_p999_s);
    v.field("solve_cpu_time_max_s", solve_cpu_time_max_s);
    v.field("max_iterations", max_iterations);
    v.field("below_reference_steps", below_reference_steps);
    v.field("closed_loop_cost", closed_loop_cost);
    v.field("closed_loop_cost_tracking", closed_loop_cost_tracking);
    v.field("closed_loop_cost_pressure_rate", closed_loop_cost_pressure_rate);
    v.field("closed_loop_cost_motor", closed_loop_cost_motor);
    v.field("closed_loop_cost_pump", closed_loop_cost_pump);
    v.field("mean_motor_displacement_settled", mean_motor_displacement_settled);
    v.field("mean_pressure_settled_Pa", mean_pressure_settled_Pa);
    v.field("peak_pressure_settled_Pa", peak_pressure_settled_Pa);
    v.field("rms_pressure_rate_settled_Pa_s", rms_pressure_rate_settled_Pa_s);
    v.field("estimation_rms_error", estimation_rms_error);
    v.field("target", target);
  }
};

// A row of runs/cl-<id>.csv: one sampling step of a closed-loop run
// (docs/results.md). NaN is an empty field.
struct TrajectoryRow {
  double t_s = 0, reference = 0, output = 0, pump_speed_rad_s = 0, load_torque_Nm = 0;
  double alpha_M = 0, alpha_P = 0, dp_Pa = 0, omega_M_rad_s = 0;  // the plant's true state
  double est_alpha_M = 0, est_alpha_P = 0, est_dp_Pa = 0, est_omega_M_rad_s = 0, est_q_U_m3_s = 0,
         est_tau_U_Nm = 0;                      // the UKF's estimate
  double true_q_U_m3_s = 0, true_tau_U_Nm = 0;  // the plant's disturbances
  double y_dp_Pa = 0, y_omega_M_rad_s = 0;      // the measurement
  double u_M = 0, u_P = 0;                      // the input applied
  std::string solve_status;
  int iterations = 0;
  double cost = 0, solve_time_s = 0, solve_cpu_time_s = 0, plant_time_s = 0, estimator_time_s = 0;
  double stability_criterion = 0;  // eq. 18
  double optimal_cost = 0, suboptimality = 0;
  // A controller on a target: instructions of the step, of its solve, of
  // the solve's longest iteration and of the step less its iterations
  // (empty on the host).
  double target_step_instructions = 0, target_solve_instructions = 0,
         target_longest_iteration_instructions = 0, target_fixed_instructions = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("t_s", t_s);
    v.field("reference", reference);
    v.field("output", output);
    v.field("pump_speed_rad_s", pump_speed_rad_s);
    v.field("load_torque_Nm", load_torque_Nm);
    v.field("alpha_M", alpha_M);
    v.field("alpha_P", alpha_P);
    v.field("dp_Pa", dp_Pa);
    v.field("omega_M_rad_s", omega_M_rad_s);
    v.field("est_alpha_M", est_alpha_M);
    v.field("est_alpha_P", est_alpha_P);
    v.field("est_dp_Pa", est_dp_Pa);
    v.field("est_omega_M_rad_s", est_omega_M_rad_s);
    v.field("est_q_U_m3_s", est_q_U_m3_s);
    v.field("est_tau_U_Nm", est_tau_U_Nm);
    v.field("true_q_U_m3_s", true_q_U_m3_s);
    v.field("true_tau_U_Nm", true_tau_U_Nm);
    v.field("y_dp_Pa", y_dp_Pa);
    v.field("y_omega_M_rad_s", y_omega_M_rad_s);
    v.field("u_M", u_M);
    v.field("u_P", u_P);
    v.field("solve_status", solve_status);
    v.field("iterations", iterations);
    v.field("cost", cost);
    v.field("solve_time_s", solve_time_s);
    v.field("solve_cpu_time_s", solve_cpu_time_s);
    v.field("plant_time_s", plant_time_s);
    v.field("estimator_time_s", estimator_time_s);
    v.field("stability_criterion", stability_criterion);
    v.field("optimal_cost", optimal_cost);
    v.field("suboptimality", suboptimality);
    v.field("target_step_instructions", target_step_instructions);
    v.field("target_solve_instructions", target_solve_instructions);
    v.field("target_longest_iteration_instructions", target_longest_iteration_instructions);
    v.field("target_fixed_instructions", target_fixed_instructions);
  }
};

// One solve of an open-loop run: a row of open_loop/ol-<id>.json's
// `instances` and of its CSV. experiments/open_loop.cpp fills it.
struct OpenLoopRow {
  int instance = 0;
  std::string source;
  std::string start;  // "cold" or "warm"
  double sampling_time_s = 0;
  std::string status;
  bool success = false;
  bool claimed_converged = false;  // the back end claimed convergence (verified or not)
  double cost = 0, best_known_cost = 0;
  double suboptimality = 0;  // (J - J*) / max(|J*|, 1e-12)
  // optimal (within 1e-8 of J*), local_minimum (above it, and a local solve
  // from the point finds nothing lower), premature_stop (it does), or
  // no_point (the solver returned no usable point).
  std::string outcome;
  double max_bound_violation = 0, projected_gradient_norm = 0, stationarity = 0,
         verified_decrease = 0;
  int iterations = 0, cost_evaluations = 0, gradient_evaluations = 0, hessian_evaluations = 0;
  double median_time_s = 0, min_time_s = 0;
  std::string message;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("instance", instance);
    v.field("source", source);
    v.field("start", start);
    v.field("sampling_time_s", sampling_time_s);
    v.field("status", status);
    v.field("success", success);
    v.field("claimed_converged", claimed_converged);
    v.field("cost", cost);
    v.field("best_known_cost", best_known_cost);
    v.field("suboptimality", suboptimality);
    v.field("outcome", outcome);
    v.field("max_bound_violation", max_bound_violation);
    v.field("projected_gradient_norm", projected_gradient_norm);
    v.field("stationarity", stationarity);
    v.field("verified_decrease", verified_decrease);
    v.field("iterations", iterations);
    v.field("cost_evaluations", cost_evaluations);
    v.field("gradient_evaluations", gradient_evaluations);
    v.field("hessian_evaluations", hessian_evaluations);
    v.field("median_time_s", median_time_s);
    v.field("min_time_s", min_time_s);
    v.field("message", message);
  }
};

// robustness_summary.csv and .json's `summary`: one configuration across
// its draws and seeds (results/robustness.hpp). Each estimate has its 95 %
// interval beside it, NAME_ci_low and NAME_ci_high; NaN where the runs give
// none.
struct RobustnessRow {
  std::string experiment, scenario, configuration;
  int runs = 0, draws = 0, seeds = 0;
  double rms_settled_mean = 0, rms_settled_mean_ci_low = 0, rms_settled_mean_ci_high = 0;
  double rms_settled_median = 0, rms_settled_median_ci_low = 0, rms_settled_median_ci_high = 0;
  double rms_settled_p95 = 0, rms_settled_p95_ci_low = 0, rms_settled_p95_ci_high = 0;
  double rms_settled_worst = 0;
  double failure_rate = 0, failure_rate_ci_low = 0, failure_rate_ci_high = 0;
  double deadline_miss_rate = 0, deadline_miss_rate_ci_low = 0, deadline_miss_rate_ci_high = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("experiment", experiment);
    v.field("scenario", scenario);
    v.field("configuration", configuration);
    v.field("runs", runs);
    v.field("draws", draws);
    v.field("seeds", seeds);
    v.field("rms_settled_mean", rms_settled_mean);
    v.field("rms_settled_mean_ci_low", rms_settled_mean_ci_low);
    v.field("rms_settled_mean_ci_high", rms_settled_mean_ci_high);
    v.field("rms_settled_median", rms_settled_median);
    v.field("rms_settled_median_ci_low", rms_settled_median_ci_low);
    v.field("rms_settled_median_ci_high", rms_settled_median_ci_high);
    v.field("rms_settled_p95", rms_settled_p95);
    v.field("rms_settled_p95_ci_low", rms_settled_p95_ci_low);
    v.field("rms_settled_p95_ci_high", rms_settled_p95_ci_high);
    v.field("rms_settled_worst", rms_settled_worst);
    v.field("failure_rate", failure_rate);
    v.field("failure_rate_ci_low", failure_rate_ci_low);
    v.field("failure_rate_ci_high", failure_rate_ci_high);
    v.field("deadline_miss_rate", deadline_miss_rate);
    v.field("deadline_miss_rate_ci_low", deadline_miss_rate_ci_low);
    v.field("deadline_miss_rate_ci_high", deadline_miss_rate_ci_high);
  }
};

// robustness_pairs.csv: two configurations on the same plants and seeds.
struct RobustnessPair {
  std::string experiment, scenario, configuration_a, configuration_b;
  int pairs = 0;
  double a_better_fraction = 0;
  // The paired mean of a - b with its t interval.
  double mean_difference = 0, mean_difference_ci_low = 0, mean_difference_ci_high = 0;
  bool distinguishable = false;  // the interval excludes 0

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("experiment", experiment);
    v.field("scenario", scenario);
    v.field("configuration_a", configuration_a);
    v.field("configuration_b", configuration_b);
    v.field("pairs", pairs);
    v.field("a_better_fraction", a_better_fraction);
    v.field("mean_difference", mean_difference);
    v.field("mean_difference_ci_low", mean_difference_ci_low);
    v.field("mean_difference_ci_high", mean_difference_ci_high);
    v.field("distinguishable", distinguishable);
  }
};

// robustness_sensitivity.csv: the error's rank correlation with a drawn
// parameter (plant over model).
struct RobustnessSensitivity {
  std::string experiment, scenario, configuration, parameter;
  int runs = 0;
  double spearman_rho = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("experiment", experiment);
    v.field("scenario", scenario);
    v.field("configuration", configuration);
    v.field("parameter", parameter);
    v.field("runs", runs);
    v.field("spearman_rho", spearman_rho);
  }
};

// robustness_summary.json: the three tables.
struct Robustness {
  std::vector<RobustnessRow> summary;
  std::vector<RobustnessPair> pairs;
  std::vector<RobustnessSensitivity> sensitivity;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("summary", summary);
    v.field("pairs", pairs);
    v.field("sensitivity", sensitivity);
  }
};

// embedded/TARGET.csv, one row per answer of `hstbench embedded`.
struct EmbeddedAnswer {
  int instance = 0;         // index in the instances the harness ran
  std::string source;       // the instance's problem set and index in it
  std::string solver;       // coordinate_newton, projected_newton
  std::string precision;    // single, double
  std::string start;        // warm, cold
  std::string status;       // SolveStatus
  double iterations = 0;    // the solver's iterations (sweeps)
  double instructions = 0;  // SysTick ticks times the calibrated instructions a tick
  double mallocs = 0;       // malloc calls inside the solve
  // The solve's deadline on the target's counter, in instructions (0: none).
  double deadline_instructions = 0;
  double sampling_time_s = 0;  // the instance's Ts, which the solve must fit
  double cost = 0;             // J of the answer, evaluated on the host in double
  double host_cost = 0;        // J of the host's own solve of the same configuration
  std::string check;           // ok, failed
  std::string detail;          // what the check measured

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("instance", instance);
    v.field("source", source);
    v.field("solver", solver);
    v.field("precision", precision);
    v.field("start", start);
    v.field("status", status);
    v.field("iterations", iterations);
    v.field("instructions", instructions);
    v.field("mallocs", mallocs);
    v.field("deadline_instructions", deadline_instructions);
    v.field("sampling_time_s", sampling_time_s);
    v.field("cost", cost);
    v.field("host_cost", host_cost);
    v.field("check", check);
    v.field("detail", detail);
  }
};

// One solver, precision and start over the instances of a target run.
struct EmbeddedConfiguration {
  std::string configuration;  // "projected_newton single warm"
  int solves = 0, passed = 0, converged = 0;
  double median_instructions = 0, max_instructions = 0;
  double max_iterations = 0, max_mallocs_in_a_solve = 0;
  double max_time_s = 0;  // the worst solve at the target's clock
  // The worst solve's time over its own instance's Ts; it fits at most
  // share_of_ts of it.
  double max_share_of_ts = 0;
  bool fits = false;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("configuration", configuration);
    v.field("solves", solves);
    v.field("passed", passed);
    v.field("converged", converged);
    v.field("median_instructions", median_instructions);
    v.field("max_instructions", max_instructions);
    v.field("max_iterations", max_iterations);
    v.field("max_mallocs_in_a_solve", max_mallocs_in_a_solve);
    v.field("max_time_s", max_time_s);
    v.field("max_share_of_ts", max_share_of_ts);
    v.field("fits", fits);
  }
};

struct EmbeddedCalibrationLoop {
  double instructions = 0, ticks = 0;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("instructions", instructions);
    v.field("ticks", ticks);
  }
};

struct EmbeddedCalibration {
  double instructions_per_tick = 0;  // by the first loop; the second agrees to 1 %
  std::vector<EmbeddedCalibrationLoop> loops;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("instructions_per_tick", instructions_per_tick);
    v.field("loops", loops);
  }
};

// The firmware's own figures: the ELF's sections and what the harness measured.
struct EmbeddedMemory {
  double flash_bytes = 0;           // text + data
  double static_ram_bytes = 0;      // data + bss
  double solver_storage_bytes = 0;  // the solvers' storage, allocated at the set-up
  double heap_bytes_at_end = 0;     // the whole heap: the storage and the harness's buffers
  double peak_stack_bytes = 0;      // painted stack found touched
  double sbrk_calls_after_setup = 0;

  // What a controller needs: static data, the solvers' storage and the stack.
  double ram_bytes() const { return static_ram_bytes + solver_storage_bytes + peak_stack_bytes; }

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("flash_bytes", flash_bytes);
    v.field("static_ram_bytes", static_ram_bytes);
    v.field("solver_storage_bytes", solver_storage_bytes);
    v.field("heap_bytes_at_end", heap_bytes_at_end);
    v.field("peak_stack_bytes", peak_stack_bytes);
    v.field("sbrk_calls_after_setup", sbrk_calls_after_setup);
  }
};

// A problem set of the folder the run took, or left out and why.
struct EmbeddedProblemSet {
  std::string name;      // problem_sets/<name>.json
  int instances = 0;     // the instances taken from it
  std::string left_out;  // "" when it ran, else the reason

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("name", name);
    v.field("instances", instances);
    v.field("left_out", left_out);
  }
};

// embedded/TARGET.json: one target run.
struct EmbeddedTarget {
  std::string target;        // cortex-m4f, cortex-m7
  std::string qemu_machine;  // QEMU's -M
  std::string fpu;           // what the FPU computes in hardware
  double clock_hz = 0;       // the clock of the time figures
  std::string time_basis;    // how a time follows from the instructions
  double share_of_ts = 0;    // the share of its Ts a solve may take
  int answers = 0, passed = 0;
  std::vector<EmbeddedProblemSet> problem_sets;
  EmbeddedCalibration calibration;
  EmbeddedMemory memory;
  std::vector<EmbeddedConfiguration> configurations;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("target", target);
    v.field("qemu_machine", qemu_machine);
    v.field("fpu", fpu);
    v.field("clock_hz", clock_hz);
    v.field("time_basis", time_basis);
    v.field("share_of_ts", share_of_ts);
    v.field("answers", answers);
    v.field("passed", passed);
    v.field("problem_sets", problem_sets);
    v.field("calibration", calibration);
    v.field("memory", memory);
    v.field("configurations", configurations);
  }
};

}  // namespace hst::record
