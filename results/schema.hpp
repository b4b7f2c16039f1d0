// The results folder's schema (docs/results.md), named once: the files, the
// keys of the JSON records, the columns of the CSV files, and the
// definitions the summaries use (tolerance profiles, the shifted geometric
// mean's shift, quantiles). The writers in results/ and campaign/ and the
// report in reports/ both use these names; this header depends on nothing,
// so the report links no solver or plant code.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hst::schema {

inline constexpr int kVersion = 4;

namespace file {
inline constexpr const char* kManifest = "manifest.json";
inline constexpr const char* kRuns = "runs";                 // cl-<id>.json and .csv
inline constexpr const char* kProblemSets = "problem_sets";  // ps-<id>.json
inline constexpr const char* kOpenLoop = "open_loop";        // ol-<id>.json and .csv
inline constexpr const char* kSummary = "summary.csv";
inline constexpr const char* kOpenLoopSummary = "open_loop_summary.csv";
inline constexpr const char* kPerformanceRatios = "performance_ratios.csv";
// Across draws and seeds (results/robustness.hpp); written when there are groups.
inline constexpr const char* kRobustnessSummary = "robustness_summary.csv";
inline constexpr const char* kRobustnessPairs = "robustness_pairs.csv";
inline constexpr const char* kRobustnessSensitivity = "robustness_sensitivity.csv";
inline constexpr const char* kRobustnessJson = "robustness_summary.json";
}  // namespace file

// Keys shared by the manifest and the run records.
namespace key {
inline constexpr const char* kSchemaVersion = "schema_version";
inline constexpr const char* kId = "id";
inline constexpr const char* kDefinition = "definition";
inline constexpr const char* kResolved = "resolved";
inline constexpr const char* kStatus = "status";
inline constexpr const char* kMessage = "message";
inline constexpr const char* kSummary = "summary";
inline constexpr const char* kSteps = "steps";
inline constexpr const char* kSolverFailures = "solver_failures";
inline constexpr const char* kFirstSolverFailure = "first_solver_failure";
inline constexpr const char* kWallTime = "wall_time_s";
inline constexpr const char* kInstances = "instances";
inline constexpr const char* kProblemSet = "problem_set";
// manifest.json
inline constexpr const char* kCampaign = "campaign";
inline constexpr const char* kConfigHash = "config_hash";
inline constexpr const char* kShard = "shard";
inline constexpr const char* kProvenance = "provenance";
inline constexpr const char* kConfig = "config";
inline constexpr const char* kVerdict = "verdict";  // in config: the campaign's verdict rules
inline constexpr const char* kFinishedAt = "finished_at";
inline constexpr const char* kLoadAverageAtEnd = "load_average_at_end";
inline constexpr const char* kMergedFrom = "merged_from";
inline constexpr const char* kMissingShards = "missing_shards";        // a partial merge
inline constexpr const char* kUnfinishedShards = "unfinished_shards";  // a partial merge
inline constexpr const char* kMixedBuilds = "mixed_builds";  // runs made by more than one build
inline constexpr const char* kResumes = "resumes";           // provenance of each --resume
}  // namespace key

// The `definition` of a run: what the campaign file asked for
// (config/campaign_file.cpp writes it). The scenario and the controller are
// their files as written, each with its name.
namespace definition {
inline constexpr const char* kKind = "kind";  // closed_loop, open_loop
inline constexpr const char* kExperiment = "experiment";
inline constexpr const char* kVariant = "variant";
inline constexpr const char* kScenario = "scenario";
inline constexpr const char* kController = "controller";
inline constexpr const char* kSeed = "seed";
inline constexpr const char* kName = "name";               // of the scenario and the controller
inline constexpr const char* kProblemSet = "problem_set";  // an open-loop run's
// A parameter block's base set, the others overriding its values:
// {set: rostock_like, C_H: 1.5e-12} (config/instance_file.cpp reads it).
inline constexpr const char* kParameterSet = "set";
}  // namespace definition

// The manifest's `config`: the campaign file as written, and what it expanded to.
namespace config {
inline constexpr const char* kSource = "source";
inline constexpr const char* kClosedLoopRuns = "closed_loop_runs";  // their definitions, in order
inline constexpr const char* kProblemSets = "problem_sets";
inline constexpr const char* kOpenLoopRuns = "open_loop_runs";
}  // namespace config

// The config's `verdict` block (config/verdict_rules_file.cpp): the primary
// criterion, and for each criterion one margin, relative or absolute.
namespace verdict_rules {
inline constexpr const char* kCriterion = "criterion";
inline constexpr const char* kMargins = "margins";
inline constexpr const char* kRelative = "relative";
inline constexpr const char* kAbsolute = "absolute";
inline constexpr const char* kClosedLoopCost = "closed_loop_cost";  // the criteria, as named
inline constexpr const char* kTracking = "tracking";
}  // namespace verdict_rules

// The `resolved` block of a closed-loop run: what the run was, every default
// applied.
namespace resolved {
inline constexpr const char* kObjective = "objective";
inline constexpr const char* kHorizon = "horizon";
inline constexpr const char* kSamplingTime = "sampling_time_s";
inline constexpr const char* kDiscretisation = "discretisation";
inline constexpr const char* kEstimatorDiscretisation = "estimator_discretisation";
inline constexpr const char* kDeadline = "deadline_s";
inline constexpr const char* kUMBounds = "u_M_bounds";
inline constexpr const char* kUPBounds = "u_P_bounds";
inline constexpr const char* kPlantParameters = "plant_parameters";
inline constexpr const char* kModelParameters = "model_parameters";
inline constexpr const char* kPlantParameterValues = "plant_parameter_values";
inline constexpr const char* kModelParameterValues = "model_parameter_values";
inline constexpr const char* kSolver = "solver";  // {name, options}
inline constexpr const char* kSolverName = "name";
inline constexpr const char* kSolverOptions = "options";
// The option of the solvers that have a float path, and its value there;
// the start every solver takes (tests/config/solver_options_file_test.cpp
// ties them to the solvers' names).
inline constexpr const char* kPrecision = "precision";
inline constexpr const char* kSinglePrecision = "single";
inline constexpr const char* kInitialGuess = "initial_guess";  // every solver's option
// The scenario's length, its settling time and its sensor's noise.
inline constexpr const char* kDuration = "duration_s";
inline constexpr const char* kSettlingTime = "settling_time_s";
inline constexpr const char* kSensorSigmaDp = "sensor_sigma_dp_Pa";
inline constexpr const char* kSensorSigmaOmega = "sensor_sigma_omega_rad_s";
// The back end's own iteration option (sweeps, max_iterations, ...), capped by the budget.
inline constexpr const char* kIterationLimit = "iteration_limit";
inline constexpr const char* kCost = "cost";  // the weights and the pressure term, below
// core/parameters.hpp: the pressure/speed mode at the full motor setting, rad/s.
inline constexpr const char* kPlantNaturalFrequency = "plant_natural_frequency_rad_s";
inline constexpr const char* kModelNaturalFrequency = "model_natural_frequency_rad_s";
inline constexpr const char* kPlantDampingRatio = "plant_damping_ratio";
inline constexpr const char* kModelDampingRatio = "model_damping_ratio";
namespace cost {
inline constexpr const char* kW1 = "w1";
inline constexpr const char* kW2 = "w2";
inline constexpr const char* kW3 = "w3";
inline constexpr const char* kW4 = "w4";
inline constexpr const char* kP = "p";
inline constexpr const char* kWduM = "w_du_M";
inline constexpr const char* kWduP = "w_du_P";
inline constexpr const char* kPressureTerm = "pressure_term";
inline constexpr const char* kPressureUnit = "pressure_unit";
}  // namespace cost
}  // namespace resolved

// Values of `status` in manifest.json and in run records.
namespace status {
inline constexpr const char* kRunning = "running";
inline constexpr const char* kComplete = "complete";
inline constexpr const char* kInterrupted = "interrupted";
inline constexpr const char* kPartial = "partial";  // merged with shards missing or unfinished
inline constexpr const char* kOk = "ok";            // a run or problem set that finished as asked
inline constexpr const char* kFailed = "failed";    // an exception: no trajectory
// Solve statuses that count as a success (SolveStatus names).
inline constexpr const char* kConverged = "converged";
inline constexpr const char* kCompleted = "completed";
}  // namespace status

// The `summary` of a closed-loop run is results/records.hpp's
// ClosedLoopSummary. Its input-quality figures take the applied inputs after
// the settling time: total variation sum |u_k - u_k-1|, sign changes of the
// increment (increments below kStillIncrement ignored), and the longest
// alternation: consecutive increments of at least kChatterIncrement (both
// inputs are dimensionless, u_M in [eps_M, 1], u_P in [-1, 1]), each of the
// opposite sign to the one before. A run chatters when that alternation
// lasts kChatterSteps steps or more.
namespace summary {
inline constexpr double kStillIncrement = 1e-6;
inline constexpr double kChatterIncrement = 0.05;
inline constexpr int kChatterSteps = 20;
}  // namespace summary

// Columns of runs/cl-<id>.csv that the report reads: results/records.hpp's
// TrajectoryRow defines them all (tests/results/records_test.cpp ties
// these names to it).
namespace trajectory {
inline constexpr const char* kTime = "t_s";
inline constexpr const char* kReference = "reference";
inline constexpr const char* kOutput = "output";
inline constexpr const char* kPumpSpeed = "pump_speed_rad_s";
inline constexpr const char* kLoadTorque = "load_torque_Nm";
inline constexpr const char* kAlphaM = "alpha_M";
inline constexpr const char* kAlphaP = "alpha_P";
inline constexpr const char* kPressure = "dp_Pa";
inline constexpr const char* kOmegaM = "omega_M_rad_s";
inline constexpr const char* kUM = "u_M";
inline constexpr const char* kUP = "u_P";
inline constexpr const char* kSolveStatus = "solve_status";
inline constexpr const char* kSolveTime = "solve_time_s";
inline constexpr const char* kSolveCpuTime = "solve_cpu_time_s";
inline constexpr const char* kIterations = "iterations";
inline constexpr const char* kStabilityCriterion = "stability_criterion";
inline constexpr const char* kOptimalCost = "optimal_cost";
inline constexpr const char* kSuboptimality = "suboptimality";
}  // namespace trajectory

// Open-loop rows (open_loop/ol-<id>.json) and their summaries.
namespace open_loop {
inline constexpr const char* kProblemSet = "problem_set";
inline constexpr const char* kStart = "start";
inline constexpr const char* kProfile = "profile";
inline constexpr const char* kMaxSuboptimality = "max_suboptimality";
inline constexpr const char* kController = "controller";
inline constexpr const char* kInstance = "instance";
inline constexpr const char* kInstances = "instances";
inline constexpr const char* kSuccesses = "successes";
inline constexpr const char* kSuccessRate = "success_rate";
inline constexpr const char* kShift = "shift_s";
inline constexpr const char* kShiftedGeometricMean = "shifted_geometric_mean_time_s";
inline constexpr const char* kRatio = "ratio";
inline constexpr const char* kSuccess = "success";
inline constexpr const char* kClaimedConverged = "claimed_converged";
inline constexpr const char* kOutcome =
    "outcome";  // optimal, local_minimum, premature_stop, no_point
inline constexpr const char* kClaimed = "claimed";           // summary: claims of convergence
inline constexpr const char* kVerified = "verified";         // summary: of them, verified
inline constexpr const char* kCorrectRate = "correct_rate";  // verified / claimed
inline constexpr const char* kLocalMinima = "local_minima";
inline constexpr const char* kPrematureStops = "premature_stops";
inline constexpr const char* kSuboptimality = "suboptimality";
inline constexpr const char* kMedianTime = "median_time_s";
inline constexpr const char* kSamplingTime = "sampling_time_s";
inline constexpr const char* kStatus = "status";
}  // namespace open_loop

// A solve counts as solved within a profile when it succeeded and its
// relative suboptimality is at most max_suboptimality.
struct ToleranceProfile {
  const char* name;
  double max_suboptimality;
};
inline constexpr std::array<ToleranceProfile, 3> kToleranceProfiles{
    {{"high", 1e-9}, {"medium", 1e-6}, {"low", 1e-3}}};
// The profile the report's performance-profile figure shows.
inline constexpr const char* kShownProfile = "medium";

// The shifted geometric mean's shift, as a fraction of the sampling time
// (5 us at Ts = 50 ms); a failed solve counts as the whole sampling time.
inline constexpr double kGeometricMeanShiftPerSamplingTime = 1e-4;

// A variant label split into the rest and its draw: "x=1,draw=3" -> ("x=1",
// "draw=3"); ("x=1", "") without one. A draw is always the label's last part.
// (No std::regex: gcc 12 warns inside it under the sanitizers.)
inline std::pair<std::string, std::string> split_draw(const std::string& variant) {
  const auto comma = variant.rfind(',');
  const std::size_t start = comma == std::string::npos ? 0 : comma + 1;
  const std::string last = variant.substr(start);
  constexpr std::string_view kDraw = "draw=";
  const bool is_draw = last.size() > kDraw.size() && last.compare(0, kDraw.size(), kDraw) == 0 &&
                       last.find_first_not_of("0123456789", kDraw.size()) == std::string::npos;
  if (!is_draw) return {variant, ""};
  return {variant.substr(0, comma == std::string::npos ? 0 : comma), last};
}

}  // namespace hst::schema
