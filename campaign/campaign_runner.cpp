#include "campaign/campaign_runner.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "config/campaign_file.hpp"
#include "config/problem_set_file.hpp"
#include "config/solver_options_file.hpp"
#include "results/results_store.hpp"
#include "results/run_records.hpp"
#include "core/config_error.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A unit of work: returns its status ("ok" or a failure), or nullopt when it
// was interrupted and wrote nothing.
struct Task {
  std::string label;
  std::function<std::optional<std::string>()> run;
  bool uses_ipopt = false;
};

// MUMPS, Ipopt's linear solver, is not reentrant (two Ipopt solves in
// parallel threads abort the process), so tasks that run Ipopt take turns.
std::mutex ipopt_turn;

class Progress {
 public:
  Progress(const RunOptions& options, int total) : options_(options), total_(total) {}

  void finished(const Task& task, const std::string& status, double seconds) {
    const std::lock_guard lock(mutex_);
    ++done_;
    failed_ += status != "ok";
    if (!options_.log) return;
    const double elapsed = seconds_since(start_);
    const double eta = elapsed / done_ * (total_ - done_);
    std::ostringstream line;
    line << "[" << done_ << "/" << total_ << "] " << failed_ << " failed, ETA " << std::fixed
         << std::setprecision(0) << eta << " s";
    if (options_.live_progress) {
      *options_.log << "\r" << line.str() << "   " << std::flush;
    } else {
      *options_.log << line.str() << ": " << task.label << ": " << status << " (" << std::fixed
                    << std::setprecision(seconds < 10.0 ? 1 : 0) << seconds << " s)\n";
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

// Runs the tasks on `jobs` threads; returns how many were interrupted.
int run_tasks(const std::vector<Task>& tasks, int jobs, Progress& progress) {
  std::atomic<std::size_t> next{0};
  std::atomic<int> interrupted{0};
  const auto worker = [&] {
    for (std::size_t i; (i = next++) < tasks.size();) {
      std::unique_lock<std::mutex> turn(ipopt_turn, std::defer_lock);
      if (tasks[i].uses_ipopt) turn.lock();
      const auto start = Clock::now();
      const std::optional<std::string> status = tasks[i].run();
      if (status) {
        progress.finished(tasks[i], *status, seconds_since(start));
      } else {
        ++interrupted;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  return interrupted;
}

Json record_header(const std::string& id, const Json& definition) {
  return {{"schema_version", kResultsSchemaVersion}, {"id", id}, {"definition", definition}};
}

std::optional<std::string> run_closed_loop_task(const ClosedLoopRun& run, const fs::path& folder,
                                                const RunOptions& options) {
  Json out = record_header(run.id, run.definition);
  const OcpDefinition& ocp = run.controller.ocp;
  out["resolved"] = {{"objective", to_string(run.scenario.objective)},
                     {"horizon", ocp.horizon},
                     {"sampling_time_s", ocp.sampling_time_s},
                     {"discretisation", to_string(ocp.discretisation)},
                     {"deadline_s", run.controller.deadline_s()},
                     {"u_M_bounds", {ocp.parameters.eps_M, 1.0}},
                     {"u_P_bounds", {-1.0, 1.0}},
                     {"plant_parameters", run.scenario.plant_parameters.name},
                     {"model_parameters", ocp.parameters.name},
                     {"solver", to_json(run.controller.solver)}};
  const auto start = Clock::now();
  try {
    const auto solver = options.make_solver(run.controller);
    ClosedLoopHooks hooks;
    hooks.stop = options.stop;
    const ClosedLoopResult result =
        run_closed_loop(run.scenario, run.controller, run.seed, *solver, hooks);
    if (result.status == "cancelled") return std::nullopt;
    std::string status = result.status, message = result.message;
    if (status == "ok" && result.unusable_solutions > 0) {
      status = "solver_failure";
      message = std::to_string(result.unusable_solutions) +
                " steps returned no finite solution, the previous input was held (first failure " +
                result.first_failure + ")";
    }
    out["status"] = status;
    out["message"] = message;
    out["steps"] = result.steps.size();
    out["solver_failures"] = result.solver_failures;
    out["first_solver_failure"] = result.first_failure;
    out["summary"] = to_json(summarise(result, run.scenario, run.controller));
    std::ostringstream csv;
    write_trajectory_csv(csv, result);
    write_file_atomically(folder / "runs" / (run.id + ".csv"), csv.str());
  } catch (const std::exception& e) {
    out["status"] = "failed";
    out["message"] = e.what();
  }
  out["wall_time_s"] = seconds_since(start);
  write_file_atomically(folder / "runs" / (run.id + ".json"), out.dump(2) + "\n");
  return out["status"].get<std::string>();
}

fs::path problem_set_file(const fs::path& folder, const std::string& id) {
  return folder / "problem_sets" / (id + ".json");
}

std::optional<std::string> problem_set_task(const ProblemSetSpec& spec, const fs::path& folder,
                                            const RunOptions& options) {
  Json out = record_header(spec.id, spec.definition);
  try {
    const std::optional<ProblemSet> set = spec.file.empty() ? build_problem_set(spec, options.stop)
                                                            : load_problem_set_file(spec.file);
    if (!set) return std::nullopt;
    out["status"] = "ok";
    out["problem_set"] = to_json(*set);
  } catch (const std::exception& e) {
    out["status"] = "failed";
    out["message"] = e.what();
  }
  write_file_atomically(problem_set_file(folder, spec.id), out.dump(1) + "\n");
  return out["status"].get<std::string>();
}

std::optional<std::string> open_loop_task(const OpenLoopRun& run, const fs::path& folder,
                                          const RunOptions& options) {
  Json out = record_header(run.id, run.definition);
  out["resolved"] = {{"solver", to_json(run.controller.solver)}};
  const auto start = Clock::now();
  try {
    const Json stored = read_json_file(problem_set_file(folder, run.problem_set_id));
    if (stored["status"] != "ok") {
      throw std::runtime_error("problem set '" + run.problem_set +
                               "' could not be built: " + stored.value("message", ""));
    }
    const ProblemSet set =
        problem_set_from_json(stored["problem_set"], problem_set_file(folder, run.problem_set_id));
    const auto rows =
        solve_problem_set(set, run.controller, run.repeats, options.make_solver, options.stop);
    if (!rows) return std::nullopt;
    std::vector<Json> instances;
    for (const OpenLoopRow& row : *rows) instances.push_back(to_json(row));
    out["status"] = "ok";
    out["message"] = "";
    out["instances"] = instances;
    write_file_atomically(folder / "open_loop" / (run.id + ".csv"), to_csv(instances));
  } catch (const std::exception& e) {
    out["status"] = "failed";
    out["message"] = e.what();
    out["instances"] = Json::array();
  }
  out["wall_time_s"] = seconds_since(start);
  write_file_atomically(folder / "open_loop" / (run.id + ".json"), out.dump(1) + "\n");
  return out["status"].get<std::string>();
}

bool in_shard(std::size_t index, const RunOptions& options) {
  return static_cast<int>(index % options.shard_count) == options.shard_index - 1;
}

}  // namespace

std::string campaign_hash(const Campaign& campaign) {
  const Json& r = campaign.resolved;
  return definition_hash({r["closed_loop_runs"], r["problem_sets"], r["open_loop_runs"]});
}

CampaignOutcome run_campaign(const Campaign& campaign, const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw ConfigError("--shard", "expected I/N with 1 <= I <= N");
  }
  CampaignOutcome outcome;
  const fs::path folder = campaign.output_dir;
  outcome.folder = folder;
  const std::string hash = campaign_hash(campaign);
  const fs::path manifest_file = folder / "manifest.json";
  if (fs::exists(manifest_file)) {
    const Json old = read_json_file(manifest_file);
    if (!options.resume) {
      throw ConfigError(folder.string(),
                        "already holds results; pass --resume to continue that campaign, or "
                        "remove the folder");
    }
    if (old.value("config_hash", "") != hash) {
      throw ConfigError(folder.string(),
                        "holds the results of a different campaign definition (config hash " +
                            old.value("config_hash", "?") + ", this file " + hash + ")");
    }
  }

  // This shard's share: every run whose position in id order falls to it.
  std::vector<const ClosedLoopRun*> closed;
  std::vector<const OpenLoopRun*> open;
  {
    std::vector<std::pair<std::string, std::size_t>> ids;
    for (std::size_t i = 0; i < campaign.closed_loop.size(); ++i) {
      ids.emplace_back(campaign.closed_loop[i].id, i);
    }
    for (std::size_t i = 0; i < campaign.open_loop.size(); ++i) {
      ids.emplace_back(campaign.open_loop[i].id, campaign.closed_loop.size() + i);
    }
    std::sort(ids.begin(), ids.end());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (!in_shard(k, options)) continue;
      const std::size_t i = ids[k].second;
      if (i < campaign.closed_loop.size()) {
        closed.push_back(&campaign.closed_loop[i]);
      } else {
        open.push_back(&campaign.open_loop[i - campaign.closed_loop.size()]);
      }
    }
  }
  std::vector<Task> first, second;
  const auto done = [&](const fs::path& file) {
    if (!fs::exists(file)) return false;
    ++outcome.skipped;
    return true;
  };
  for (const ClosedLoopRun* run : closed) {
    ++outcome.total;
    if (done(folder / "runs" / (run->id + ".json"))) continue;
    const std::string label = run->scenario.name + " / " + run->controller.name +
                              (run->variant.empty() ? "" : " [" + run->variant + "]") + " / seed " +
                              std::to_string(run->seed);
    first.push_back({label, [=, &options] { return run_closed_loop_task(*run, folder, options); },
                     !solver_entry(run->controller.solver).capabilities.reentrant});
  }
  for (const ProblemSetSpec& spec : campaign.problem_sets) {
    const bool needed = std::any_of(open.begin(), open.end(), [&](const OpenLoopRun* r) {
      return r->problem_set_id == spec.id;
    });
    if (!needed) continue;
    ++outcome.total;
    if (done(problem_set_file(folder, spec.id))) continue;
    first.push_back({"problem set " + spec.name,
                     [=, &spec, &options] { return problem_set_task(spec, folder, options); },
                     true});  // the best known costs come from Ipopt
  }
  for (const OpenLoopRun* run : open) {
    ++outcome.total;
    if (done(folder / "open_loop" / (run->id + ".json"))) continue;
    second.push_back({"open loop " + run->problem_set + " / " + run->controller.name,
                      [=, &options] { return open_loop_task(*run, folder, options); },
                      !solver_entry(run->controller.solver).capabilities.reentrant});
  }

  Json manifest = {{"schema_version", kResultsSchemaVersion},
                   {"campaign", campaign.name},
                   {"config_hash", hash},
                   {"shard", options.shard_count == 1 ? Json(nullptr)
                                                      : Json({{"index", options.shard_index},
                                                              {"count", options.shard_count}})},
                   {"status", "running"},
                   {"provenance", provenance()},
                   {"config", campaign.resolved}};
  write_file_atomically(manifest_file, manifest.dump(2) + "\n");

  Progress progress(options, static_cast<int>(first.size() + second.size()));
  const int jobs = std::max(1, options.jobs);
  int interrupted = run_tasks(first, jobs, progress);
  if (!(options.stop && options.stop->load())) interrupted += run_tasks(second, jobs, progress);
  progress.end();
  outcome.interrupted = interrupted > 0 || (options.stop && options.stop->load());
  outcome.failed = progress.failed();
  outcome.finished = progress.done();

  manifest["status"] = outcome.interrupted ? "interrupted" : "complete";
  manifest["finished_at"] = provenance()["date"];
  manifest["load_average_at_end"] = provenance()["machine"]["load_average_1min"];
  write_file_atomically(manifest_file, manifest.dump(2) + "\n");
  write_summaries(folder);
  return outcome;
}

}  // namespace hst
