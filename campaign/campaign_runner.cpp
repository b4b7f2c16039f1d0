#include "campaign/campaign_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>

#include "campaign/task_pool.hpp"
#include "config/campaign_file.hpp"
#include "config/problem_set_file.hpp"
#include "config/solver_options_file.hpp"
#include "core/config_error.hpp"
#include "embedded/host/pil_run.hpp"
#include "results/folder_lock.hpp"
#include "results/provenance.hpp"
#include "results/record_checks.hpp"
#include "results/record_json.hpp"
#include "results/results_store.hpp"
#include "results/run_identity.hpp"
#include "results/run_records.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
namespace key = schema::key;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

class Progress {
 public:
  Progress(const RunOptions& options, int total) : options_(options), total_(total) {}

  void finished(const Task& task, RunStatus status, double seconds) {
    const std::lock_guard lock(mutex_);
    ++done_;
    failed_ += status != RunStatus::kOk;
    if (!options_.log) return;
    const double elapsed = seconds_since(start_);
    const double eta = elapsed / done_ * (total_ - done_);
    std::ostringstream line;
    line << "[" << done_ << "/" << total_ << "] " << failed_ << " not ok, ETA " << std::fixed
         << std::setprecision(0) << eta << " s";
    if (options_.live_progress) {
      *options_.log << "\r" << line.str() << "   " << std::flush;
    } else {
      *options_.log << line.str() << ": " << task.label << ": " << to_string(status) << " ("
                    << std::fixed << std::setprecision(seconds < 10.0 ? 1 : 0) << seconds
                    << " s)\n";
    }
  }

  void end() const {
    if (options_.log && options_.live_progress) *options_.log << "\n";
  }

  int failed() const { return failed_; }
  int done() const { return done_; }

 private:
  const RunOptions& options_;
  const int total_;
  int done_ = 0;
  int failed_ = 0;
  std::mutex mutex_;
  const Clock::time_point start_ = Clock::now();
};

Json record_header(const std::string& id, const Json& definition) {
  return {{key::kSchemaVersion, schema::kVersion},
          {key::kId, id},
          {key::kDefinition, definition},
          {key::kProvenance, build_provenance()}};
}

// Records `status` in `out` and returns it.
RunStatus set_status(Json& out, RunStatus status, const std::string& message) {
  out[key::kStatus] = to_string(status);
  out[key::kMessage] = message;
  return status;
}

// Every numeric parameter by name: a random draw is recorded as numbers.
Json parameter_values(const HstParameters& parameters) {
  Json values = Json::object();
  for_each_parameter(parameters, [&](const char* key, double value) { values[key] = value; });
  return values;
}

// The solver's own iteration option (the registry names it), capped by the budget.
Json iteration_limit(const Controller& controller) {
  const Json options = to_json(controller.solver)["options"];
  const std::string name(solver_entry(controller.solver).iteration_option);
  const Json& option = schema::at(options, name.c_str());
  if (!option.is_number_integer()) return nullptr;
  return std::min(option.get<long long>(),
                  static_cast<long long>(controller.budget.max_iterations));
}

Json resolved_closed_loop(const ClosedLoopRun& run) {
  namespace r = schema::resolved;
  const OcpDefinition& ocp = run.controller.ocp;
  return {{r::kObjective, to_string(run.scenario.objective)},
          {r::kHorizon, ocp.horizon},
          {r::kSamplingTime, ocp.sampling_time_s},
          {r::kDiscretisation, to_string(ocp.discretisation)},
          {r::kEstimatorDiscretisation,
           to_string(run.scenario.estimator_discretisation.value_or(ocp.discretisation))},
          {r::kDeadline, run.controller.deadline_s()},
          {r::kUMBounds, {ocp.parameters.eps_M, 1.0}},
          {r::kUPBounds, {-1.0, 1.0}},
          {r::kPlantParameters, run.scenario.plant_parameters.name},
          {r::kModelParameters, ocp.parameters.name},
          {r::kPlantParameterValues, parameter_values(run.scenario.plant_parameters)},
          {r::kModelParameterValues, parameter_values(ocp.parameters)},
          {r::kCost,
           {{r::cost::kW1, ocp.cost.weights.w1},
            {r::cost::kW2, ocp.cost.weights.w2},
            {r::cost::kW3, ocp.cost.weights.w3},
            {r::cost::kW4, ocp.cost.weights.w4},
            {r::cost::kP, ocp.cost.weights.p},
            {r::cost::kWduM, ocp.cost.weights.w_du_M},
            {r::cost::kWduP, ocp.cost.weights.w_du_P},
            {r::cost::kPressureTerm, to_string(ocp.cost.pressure_term)},
            {r::cost::kPressureUnit, to_string(ocp.cost.pressure_unit)}}},
          {r::kPlantNaturalFrequency, hydraulic_natural_frequency(run.scenario.plant_parameters)},
          {r::kModelNaturalFrequency, hydraulic_natural_frequency(ocp.parameters)},
          {r::kPlantDampingRatio, hydraulic_damping_ratio(run.scenario.plant_parameters)},
          {r::kModelDampingRatio, hydraulic_damping_ratio(ocp.parameters)},
          {r::kIterationLimit, iteration_limit(run.controller)},
          {r::kDuration, run.scenario.duration_s},
          {r::kSettlingTime, run.scenario.settling_time_s},
          {r::kSensorSigmaDp, run.scenario.sigma_dp_Pa},
          {r::kSensorSigmaOmega, run.scenario.sigma_omega_rad_s},
          {r::kSolver, to_json(run.controller.solver)}};
}

std::string run_content(const ClosedLoopRun& run) {
  return schema::closed_loop_content(run.definition, resolved_closed_loop(run));
}

// On the host, or with the controller on its target under QEMU.
ClosedLoopResult closed_loop_of(const ClosedLoopRun& run, const fs::path& folder,
                                const RunOptions& options, const ClosedLoopHooks& hooks) {
  if (run.controller.target == ControllerTarget::kHost) {
    const auto solver = options.make_solver(run.controller);
    return run_closed_loop(run.scenario, run.controller, run.seed, *solver, hooks);
  }
  const embedded::TargetSpec& target =
      embedded::target_spec(std::string(enum_name(kControllerTargetNames, run.controller.target)));
  const embedded::PilOptions pil{
      .firmware = embedded::controller_firmware(target, options.firmware_root, run.controller),
      .dir = folder / "pil" / run.id,
      .mix_steps = run.measures_instruction_mix ? options.instruction_mix_steps : 0};
  return embedded::run_closed_loop_on_target(run.scenario, run.controller, run.seed, target, pil,
                                             hooks);
}

std::optional<RunStatus> run_closed_loop_task(const ClosedLoopRun& run, const fs::path& folder,
                                              const RunOptions& options) {
  Json out = record_header(run.id, run.definition);
  out[key::kResolved] = resolved_closed_loop(run);
  const auto start = Clock::now();
  RunStatus status = RunStatus::kFailed;
  try {
    ClosedLoopHooks hooks;
    hooks.stop = options.stop;
    const ClosedLoopResult result = closed_loop_of(run, folder, options, hooks);
    if (result.status == RunStatus::kCancelled) return std::nullopt;
    // Held inputs come first: a loss of the reference may follow from them.
    const bool finished =
        result.status == RunStatus::kOk || result.status == RunStatus::kLostReference;
    if (finished && result.unusable_solutions > 0) {
      status = set_status(out, RunStatus::kSolverFailure,
                          std::to_string(result.unusable_solutions) +
                              " steps returned no finite solution, the previous input was held "
                              "(first failure " +
                              result.first_failure + ")");
    } else {
      status = set_status(out, result.status, result.message);
    }
    out[key::kSteps] = result.steps.size();
    out[key::kSolverFailures] = result.solver_failures;
    out[key::kFirstSolverFailure] = result.first_failure;
    out[key::kSummary] =
        record::to_json(to_record(summarise(result, run.scenario, run.controller)));
    std::ostringstream csv;
    write_trajectory_csv(csv, result);
    write_file_atomically(folder / schema::file::kRuns / (run.id + ".csv"), csv.str());
  } catch (const ResultsWriteError&) {
    throw;                                 // not the run's failure: the campaign stops
  } catch (const std::runtime_error& e) {  // a logic_error or bad_alloc is a bug: exit 4
    status = set_status(out, RunStatus::kFailed, e.what());
  }
  out[key::kWallTime] = seconds_since(start);
  write_file_atomically(folder / schema::file::kRuns / (run.id + ".json"), json_file_text(out, 2));
  return status;
}

fs::path problem_set_file(const fs::path& folder, const std::string& id) {
  return folder / schema::file::kProblemSets / (id + ".json");
}

std::optional<RunStatus> problem_set_task(const ProblemSetSpec& spec, const fs::path& folder,
                                          const RunOptions& options) {
  Json out = record_header(spec.id, spec.definition);
  RunStatus status = RunStatus::kFailed;
  try {
    const std::optional<ProblemSet> set = spec.file.empty() ? build_problem_set(spec, options.stop)
                                                            : load_problem_set_file(spec.file);
    if (!set) return std::nullopt;
    status = set_status(out, RunStatus::kOk, "");
    out[key::kProblemSet] = to_json(*set);
  } catch (const ResultsWriteError&) {
    throw;                                 // not the run's failure: the campaign stops
  } catch (const std::runtime_error& e) {  // a logic_error or bad_alloc is a bug: exit 4
    status = set_status(out, RunStatus::kFailed, e.what());
  }
  write_file_atomically(problem_set_file(folder, spec.id), json_file_text(out, 1));
  return status;
}

std::optional<RunStatus> open_loop_task(const OpenLoopRun& run, const fs::path& folder,
                                        const RunOptions& options) {
  Json out = record_header(run.id, run.definition);
  out[key::kResolved] = {{schema::resolved::kSolver, to_json(run.controller.solver)}};
  const auto start = Clock::now();
  RunStatus status = RunStatus::kFailed;
  try {
    const fs::path set_file = problem_set_file(folder, run.problem_set_id);
    const Json stored = read_json_file(set_file);
    if (stored[key::kStatus] != schema::status::kOk) {
      throw std::runtime_error("problem set '" + run.problem_set +
                               "' could not be built: " + stored.value(key::kMessage, ""));
    }
    const ProblemSet set = problem_set_from_json(stored[key::kProblemSet], set_file);
    const auto rows =
        solve_problem_set(set, run.controller, run.repeats, options.make_solver, options.stop);
    if (!rows) return std::nullopt;
    std::vector<Json> instances;
    for (const OpenLoopRow& row : *rows) instances.push_back(record::to_json(row));
    status = set_status(out, RunStatus::kOk, "");
    out[key::kInstances] = instances;
    write_file_atomically(folder / schema::file::kOpenLoop / (run.id + ".csv"), to_csv(instances));
  } catch (const ResultsWriteError&) {
    throw;                                 // not the run's failure: the campaign stops
  } catch (const std::runtime_error& e) {  // a logic_error or bad_alloc is a bug: exit 4
    status = set_status(out, RunStatus::kFailed, e.what());
    out[key::kInstances] = Json::array();
  }
  out[key::kWallTime] = seconds_since(start);
  write_file_atomically(folder / schema::file::kOpenLoop / (run.id + ".json"),
                        json_file_text(out, 1));
  return status;
}

bool in_shard(std::size_t index, const RunOptions& options) {
  return static_cast<int>(index % options.shard_count) == options.shard_index - 1;
}

// The number of lines of a text file (0 when it cannot be read).
std::size_t line_count(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(in), {}, '\n'));
}

// What is wrong with a finished run's files, or "": its record must parse and
// have the shape of one, and a closed-loop or open-loop run that did not fail
// must have its CSV, a header and one line per step or instance. A damaged
// run is run again.
std::string damage(const fs::path& record_file) {
  Json record;
  try {
    record = read_run_record(record_file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  fs::path csv = record_file;
  csv.replace_extension(".csv");
  const bool has_csv = record_file.parent_path().filename() != schema::file::kProblemSets;
  if (!has_csv || record[key::kStatus] == schema::status::kFailed) return "";
  if (!fs::is_regular_file(csv)) return csv.string() + " is missing";
  const Json& steps = schema::at(record, key::kSteps);
  const Json& instances = schema::at(record, key::kInstances);
  const std::size_t rows = steps.is_number_unsigned() ? steps.get<std::size_t>()
                           : instances.is_array()     ? instances.size()
                                                      : 0;
  const std::size_t lines = line_count(csv);
  if (rows > 0 && lines != rows + 1) {  // (an empty table may have no header)
    return csv.string() + " has " + std::to_string(lines) + " lines, expected " +
           std::to_string(rows + 1);
  }
  return "";
}

// The manifest of an earlier run of this campaign in `folder`, checked
// against this one: the same definition, and the same build unless allowed.
// Returns null when the folder holds no results yet.
Json earlier_manifest(const fs::path& folder, const std::string& hash, const RunOptions& options) {
  const fs::path manifest_file = folder / schema::file::kManifest;
  if (!fs::exists(manifest_file)) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().filename() != FolderLock::kFileName) {
        throw ConfigError(folder.string(),
                          "is not empty and holds no results (no manifest.json); use a new or "
                          "empty folder");
      }
    }
    return nullptr;
  }
  const Json old = read_manifest(folder);
  if (!options.resume) {
    throw ConfigError(folder.string(),
                      "already holds results; pass --resume to continue that campaign, or "
                      "remove the folder");
  }
  if (old[key::kConfigHash] != hash) {
    throw ConfigError(folder.string(),
                      "holds the results of a different campaign definition "
                      "(config hash " +
                          old[key::kConfigHash].get<std::string>() + ", this file " + hash + ")");
  }
  if (!same_build(old[key::kProvenance], build_provenance()) && !options.allow_mixed_builds) {
    const Json& p = old[key::kProvenance];
    throw ConfigError(folder.string(),
                      "was run by another build (commit " + schema::at(p, "git_commit").dump() +
                          ", " + schema::at(p, "build_type").dump() + "); this is commit " +
                          build_provenance()["git_commit"].dump() +
                          ". Resuming would mix the results of two programs; pass "
                          "--allow-mixed-builds to resume anyway (the manifest and the report "
                          "then say so)");
  }
  return old;
}

}  // namespace

std::vector<std::string> repeated_runs(const Campaign& campaign) {
  std::vector<std::string> messages;
  // By the content's hash, so that 100000 runs do not keep 100000 texts;
  // runs with equal hashes are compared in full.
  std::map<std::size_t, std::vector<const ClosedLoopRun*>> by_hash;
  const auto name = [](const ClosedLoopRun& run) {
    return run.id + " (" + run.experiment + (run.variant.empty() ? "" : " [" + run.variant + "]") +
           ": " + run.scenario.name + " / " + run.controller.name + ", seed " +
           std::to_string(run.seed) + ")";
  };
  for (const ClosedLoopRun& run : campaign.closed_loop) {
    const std::string content = run_content(run);
    std::vector<const ClosedLoopRun*>& same_hash = by_hash[std::hash<std::string>{}(content)];
    const auto earlier = std::find_if(same_hash.begin(), same_hash.end(), [&](const auto* other) {
      return run_content(*other) == content;
    });
    if (earlier == same_hash.end()) {
      same_hash.push_back(&run);
    } else {
      messages.push_back("run " + name(run) + " repeats run " + name(**earlier) +
                         ": the same scenario, controller and seed, computed twice");
    }
  }
  return messages;
}

std::string campaign_hash(const Campaign& campaign) {
  const Json& r = campaign.resolved;
  return schema::definition_hash({r["closed_loop_runs"], r["problem_sets"], r["open_loop_runs"]});
}

// The prepared set, copied into `folder` unless it holds it already; the
// copy is then found done like a set this run built.
void copy_prepared_problem_set(const fs::path& prepared, const fs::path& folder,
                               const ProblemSetSpec& spec) {
  const fs::path source = problem_set_file(prepared, spec.id);
  const fs::path target = problem_set_file(folder, spec.id);
  if (fs::exists(target)) return;
  fs::create_directories(target.parent_path());
  std::ifstream in(source, std::ios::binary);
  if (!in) {
    throw ConfigError("--problem-sets-from", prepared.string() + " has no " + spec.id +
                                                 ".json (problem set " + spec.name +
                                                 "): prepare it with run --problem-sets-only");
  }
  write_file_atomically(target, std::string(std::istreambuf_iterator<char>(in), {}));
}

namespace {

// This shard's share: every run whose position in id order falls to it.
struct ShardShare {
  std::vector<const ClosedLoopRun*> closed;
  std::vector<const OpenLoopRun*> open;
};

ShardShare shard_share(const Campaign& campaign, const RunOptions& options) {
  std::vector<std::pair<std::string, std::size_t>> ids;
  for (std::size_t i = 0; i < campaign.closed_loop.size(); ++i) {
    ids.emplace_back(campaign.closed_loop[i].id, i);
  }
  for (std::size_t i = 0; i < campaign.open_loop.size(); ++i) {
    ids.emplace_back(campaign.open_loop[i].id, campaign.closed_loop.size() + i);
  }
  std::sort(ids.begin(), ids.end());
  ShardShare share;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (options.problem_sets_only || !in_shard(k, options)) continue;
    const std::size_t i = ids[k].second;
    if (i < campaign.closed_loop.size()) {
      share.closed.push_back(&campaign.closed_loop[i]);
    } else {
      share.open.push_back(&campaign.open_loop[i - campaign.closed_loop.size()]);
    }
  }
  return share;
}

// The tasks left to run: closed-loop runs and problem sets first, the open
// loop (which reads the problem sets) second.
struct Phases {
  std::vector<Task> first, second;
};

// Whether a run's file is there and sound (counted as skipped); a damaged
// one runs again.
bool already_done(const fs::path& file, const RunOptions& options, CampaignOutcome& outcome) {
  if (!fs::exists(file)) return false;
  if (const std::string problem = damage(file); !problem.empty()) {
    if (options.log) *options.log << "hstbench: running again a damaged run: " << problem << "\n";
    return false;
  }
  ++outcome.skipped;
  return true;
}

Phases tasks_to_run(const Campaign& campaign, const ShardShare& share, const RunOptions& options,
                    CampaignOutcome& outcome) {
  const fs::path folder = outcome.folder;
  Phases phases;
  for (const ClosedLoopRun* run : share.closed) {
    ++outcome.total;
    if (already_done(folder / schema::file::kRuns / (run->id + ".json"), options, outcome))
      continue;
    const std::string label = run->scenario.name + " / " + run->controller.name +
                              (run->variant.empty() ? "" : " [" + run->variant + "]") + " / seed " +
                              std::to_string(run->seed);
    phases.first.push_back({label,
                            [=, &options] { return run_closed_loop_task(*run, folder, options); },
                            solver_entry(run->controller.solver).capabilities.reentrant});
  }
  for (const ProblemSetSpec& spec : campaign.problem_sets) {
    const bool needed =
        options.problem_sets_only ||
        std::any_of(share.open.begin(), share.open.end(),
                    [&](const OpenLoopRun* r) { return r->problem_set_id == spec.id; });
    if (!needed) continue;
    if (!options.prepared_problem_sets.empty()) {
      copy_prepared_problem_set(options.prepared_problem_sets, folder, spec);
    }
    ++outcome.total;
    if (already_done(problem_set_file(folder, spec.id), options, outcome)) continue;
    phases.first.push_back(
        {"problem set " + spec.name,
         [=, &spec, &options] { return problem_set_task(spec, folder, options); },
         solver_entry(IpoptOptions{}).capabilities.reentrant});  // best known costs
  }
  for (const OpenLoopRun* run : share.open) {
    ++outcome.total;
    if (already_done(folder / schema::file::kOpenLoop / (run->id + ".json"), options, outcome)) {
      continue;
    }
    phases.second.push_back({"open loop " + run->problem_set + " / " + run->controller.name,
                             [=, &options] { return open_loop_task(*run, folder, options); },
                             solver_entry(run->controller.solver).capabilities.reentrant});
  }
  return phases;
}

// The manifest of a run that starts or resumes: the first run's provenance
// stays, and each resume adds its own.
Json running_manifest(const Campaign& campaign, const std::string& hash, const RunOptions& options,
                      const Json& earlier) {
  Json manifest = {{key::kSchemaVersion, schema::kVersion},
                   {key::kCampaign, campaign.name},
                   {key::kConfigHash, hash},
                   {key::kShard, options.shard_count == 1 ? Json(nullptr)
                                                          : Json({{"index", options.shard_index},
                                                                  {"count", options.shard_count}})},
                   {key::kStatus, schema::status::kRunning},
                   {key::kProvenance, provenance()},
                   {key::kConfig, campaign.resolved}};
  if (earlier.is_null()) return manifest;
  manifest[key::kProvenance] = earlier[key::kProvenance];
  manifest[key::kResumes] =
      schema::at(earlier, key::kResumes).is_array() ? earlier[key::kResumes] : Json::array();
  manifest[key::kResumes].push_back(provenance());
  if (earlier.contains(key::kMixedBuilds) ||
      !same_build(earlier[key::kProvenance], build_provenance())) {
    manifest[key::kMixedBuilds] = true;
  }
  return manifest;
}

// Runs both phases on the pool; where a result cannot be written, the
// manifest records why, if the disk still lets it, and the error goes on.
void run_phases(const Phases& phases, const RunOptions& options, Json& manifest,
                const fs::path& manifest_file, CampaignOutcome& outcome) {
  const std::size_t count = phases.first.size() + phases.second.size();
  Progress progress(options, static_cast<int>(count));
  const int jobs = std::clamp(options.jobs, 1, std::max<int>(1, count));
  const TaskFinished finished = [&](const Task& task, RunStatus status, double seconds) {
    progress.finished(task, status, seconds);
  };
  int interrupted = 0;
  try {
    interrupted = run_tasks(phases.first, jobs, finished);
    if (!(options.stop && options.stop->load())) {
      interrupted += run_tasks(phases.second, jobs, finished);
    }
  } catch (const std::exception& e) {
    progress.end();
    manifest[key::kStatus] = schema::status::kFailed;
    manifest[key::kMessage] = e.what();
    try {
      write_file_atomically(manifest_file, json_file_text(manifest, 2));
    } catch (const ResultsWriteError&) {
    }
    throw;
  }
  progress.end();
  outcome.interrupted = interrupted > 0 || (options.stop && options.stop->load());
  outcome.failed = progress.failed();
  outcome.finished = progress.done();
}

}  // namespace

CampaignOutcome run_campaign(const Campaign& campaign, const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw ConfigError("--shard", "expected I/N with 1 <= I <= N");
  }
  CampaignOutcome outcome;
  const fs::path folder = campaign.output_dir;
  outcome.folder = folder;
  const FolderLock lock(folder, FolderLock::Mode::kExclusive);
  const std::string hash = campaign_hash(campaign);
  const fs::path manifest_file = folder / schema::file::kManifest;
  const Json earlier = earlier_manifest(folder, hash, options);

  const Phases phases = tasks_to_run(campaign, shard_share(campaign, options), options, outcome);
  Json manifest = running_manifest(campaign, hash, options, earlier);
  write_file_atomically(manifest_file, json_file_text(manifest, 2));
  run_phases(phases, options, manifest, manifest_file, outcome);

  manifest[key::kStatus] =
      outcome.interrupted ? schema::status::kInterrupted : schema::status::kComplete;
  const Json end = provenance();
  manifest[key::kFinishedAt] = end["date"];
  manifest[key::kLoadAverageAtEnd] = end["machine"]["load_average_1min"];
  write_file_atomically(manifest_file, json_file_text(manifest, 2));
  write_summaries(folder);
  return outcome;
}

}  // namespace hst
