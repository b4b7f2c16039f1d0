// The campaign runner: interrupted and resumed, or split into shards and
// merged, it ends with the same results as one uninterrupted run; a solver
// that throws or returns NaN fails only its own runs; every file it writes
// parses back and has the documented fields (docs/results.md).
#include "campaign/campaign_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/campaign_file.hpp"
#include "config/problem_set_file.hpp"
#include "core/config_error.hpp"
#include "results/merge.hpp"
#include "results/record_json.hpp"
#include "results/records.hpp"
#include "results/results_store.hpp"
#include "results/schema.hpp"
#include "tests/campaign/small_campaign.hpp"
#include "tests/temp_file.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using testing::HasSubstr;
using testing_support::small_campaign;
using testing_support::small_campaign_with;
using testing_support::TempDir;

Campaign campaign_into(const TempDir& dir, const std::string& output) {
  return load_campaign(dir.write(output + ".yaml", small_campaign(dir.path(output))));
}

// A CSV file without the columns that depend on timing (they differ from run
// to run): times, time ratios and deadline misses.
std::vector<std::vector<std::string>> untimed(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields, kept;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    if (keep.empty()) {
      for (const std::string& name : fields) {
        keep.push_back(name.find("time") == std::string::npos && name != "ratio" &&
                       name != "deadline_misses");
      }
    }
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) kept.push_back(fields[i]);
    }
    rows.push_back(kept);
  }
  return rows;
}

void expect_same_results(const fs::path& a, const fs::path& b) {
  for (const char* file : {"summary.csv", "open_loop_summary.csv", "performance_ratios.csv"}) {
    const auto rows = untimed(a / file);
    EXPECT_GT(rows.size(), 1u) << file;
    EXPECT_EQ(rows, untimed(b / file)) << file;
  }
}

// A sweep value equal to the default (heun), or a parameter set restated,
// repeats another experiment's run: it is named, once per repeat; a sweep
// that changes something is not.
TEST(CampaignRunner, RunsThatRepeatAnotherExperimentsAreNamed) {
  const TempDir dir;
  EXPECT_TRUE(repeated_runs(load_campaign(dir.write("a.yaml", small_campaign("out")))).empty());
  const auto messages = repeated_runs(load_campaign(
      dir.write("b.yaml", small_campaign_with("out", testing_support::kRepeatingExperiment))));
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_THAT(messages[0], HasSubstr("again [discretisation=heun,parameter_set=rostock_like]: "
                                     "velocity_constant / newton, seed 1) repeats run"));
  EXPECT_THAT(messages[0], HasSubstr("(main: velocity_constant / newton, seed 1)"));
}

TEST(CampaignRunner, InterruptedAndResumedEndsWithTheSameResults) {
  const TempDir dir;
  const Campaign whole = campaign_into(dir, "whole");
  const CampaignOutcome reference = run_campaign(whole, {});
  EXPECT_FALSE(reference.interrupted);
  EXPECT_EQ(reference.finished, reference.total);
  EXPECT_EQ(reference.total, 13);  // 10 closed-loop runs, 1 problem set, 2 open-loop runs

  const Campaign split = campaign_into(dir, "split");
  std::atomic<bool> stop{false};
  RunOptions options;
  options.stop = &stop;
  int solvers_made = 0;
  options.make_solver = [&](const Controller& c) {
    if (++solvers_made == 4) stop = true;  // Ctrl-C during the fourth run
    return c.make_solver();
  };
  const CampaignOutcome first = run_campaign(split, options);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.finished, 3);
  EXPECT_THROW(run_campaign(split, {}), ConfigError);  // a used folder needs --resume

  // A kill -9 as well: one finished run lost its JSON, a temporary file is left.
  const fs::path runs = fs::path(split.output_dir) / "runs";
  fs::remove(runs / (split.closed_loop[0].id + ".json"));
  std::ofstream(runs / (split.closed_loop[1].id + ".json.tmp.1.1")) << "{ half a";
  stop = false;
  options.resume = true;
  const CampaignOutcome resumed = run_campaign(split, options);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.skipped + resumed.finished, resumed.total);
  EXPECT_GE(resumed.skipped, 2);
  expect_same_results(whole.output_dir, split.output_dir);
}

TEST(CampaignRunner, TwoShardsMergedEqualTheUnshardedRun) {
  const TempDir dir;
  const Campaign whole = campaign_into(dir, "whole");
  run_campaign(whole, {.jobs = 2});
  std::vector<fs::path> shards;
  int total = 0;
  for (int i = 1; i <= 2; ++i) {
    Campaign shard = campaign_into(dir, "whole");
    shard.output_dir = dir.path("shard" + std::to_string(i));
    const CampaignOutcome outcome =
        run_campaign(shard, {.jobs = 2, .shard_index = i, .shard_count = 2});
    total += static_cast<int>(std::distance(
        fs::directory_iterator(fs::path(shard.output_dir) / "runs"), fs::directory_iterator{}));
    EXPECT_LT(outcome.total, 13);
    shards.push_back(shard.output_dir);
  }
  EXPECT_EQ(total, 20);  // each run's JSON and CSV in exactly one shard
  merge_results(shards, dir.path("merged"));
  expect_same_results(whole.output_dir, dir.path("merged"));
  const Json manifest = read_json_file(fs::path(dir.path("merged")) / "manifest.json");
  EXPECT_EQ(manifest["merged_from"].size(), 2u);

  Campaign other = load_campaign(dir.write("o.yaml", small_campaign(dir.path("other"), "")));
  other.closed_loop.pop_back();
  other.resolved["closed_loop_runs"].erase(other.resolved["closed_loop_runs"].size() - 1);
  run_campaign(other, {});
  EXPECT_THROW(merge_results({shards[0], other.output_dir}, dir.path("bad")), ConfigError);
}

// A back end that throws `Exception` with `message` on every solve.
template <typename Exception>
class ThrowingSolver final : public Solver {
 public:
  explicit ThrowingSolver(const char* message)
      : Solver("throwing", InitialGuess::kWarmStart, 1), message_(message) {}
  void do_solve(const Ocp&, const SolveRequest&, SolveResult&) override {
    throw Exception(message_);
  }

 private:
  const char* message_;
};

class NanSolver final : public Solver {
 public:
  NanSolver() : Solver("nan", InitialGuess::kWarmStart, 1) {}
  void do_solve(const Ocp& ocp, const SolveRequest&, SolveResult& result) override {
    result.u = Eigen::VectorXd::Constant(ocp.num_variables(), std::nan(""));
    result.status = SolveStatus::kConverged;
  }
};

TEST(CampaignRunner, AThrowingOrNanSolverFailsOnlyItsOwnRuns) {
  const TempDir dir;
  const Campaign c = campaign_into(dir, "out");
  RunOptions options;
  options.make_solver = [](const Controller& controller) -> std::unique_ptr<Solver> {
    if (controller.name == "paper") {
      return std::make_unique<ThrowingSolver<std::runtime_error>>("the back end fell over");
    }
    if (controller.ocp.horizon == 3) return std::make_unique<NanSolver>();
    return controller.make_solver();
  };
  const CampaignOutcome outcome = run_campaign(c, options);
  EXPECT_EQ(outcome.finished, outcome.total);
  for (const ClosedLoopRun& run : c.closed_loop) {
    const Json record = read_json_file(fs::path(c.output_dir) / "runs" / (run.id + ".json"));
    if (run.controller.name == "paper") {  // the framework turns the throw into a status
      EXPECT_EQ(record["status"], "solver_failure");
      EXPECT_THAT(record["message"].get<std::string>(), HasSubstr("the back end fell over"));
    } else if (run.variant == "horizon=3") {
      EXPECT_EQ(record["status"], "solver_failure");
    } else {
      EXPECT_EQ(record["status"], "ok") << run.variant;
    }
  }
  EXPECT_EQ(outcome.failed, 4 + 1);  // the "paper" closed-loop runs and the horizon=3 one
  // Open loop, each instance the throwing solver met is a failed row.
  for (const OpenLoopRun& run : c.open_loop) {
    const Json record = read_json_file(fs::path(c.output_dir) / "open_loop" / (run.id + ".json"));
    for (const Json& row : record["instances"]) {
      EXPECT_EQ(row["success"], run.controller.name != "paper");
      if (run.controller.name == "paper") {
        EXPECT_EQ(row["status"], "solver_error");
      }
    }
  }
}

// A logic_error is a bug, not a run's outcome: it stops the campaign (the
// command line's exit 4) instead of becoming a failed run, and the manifest
// says why.
TEST(CampaignRunner, ABugStopsTheCampaignInsteadOfBecomingRunData) {
  const TempDir dir;
  const Campaign c = campaign_into(dir, "out");
  RunOptions options;
  options.make_solver = [](const Controller& controller) -> std::unique_ptr<Solver> {
    if (controller.name == "paper") {
      return std::make_unique<ThrowingSolver<std::logic_error>>("an index past the end");
    }
    return controller.make_solver();
  };
  EXPECT_THROW(run_campaign(c, options), std::logic_error);
  const Json manifest = read_json_file(fs::path(c.output_dir) / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_THAT(manifest["message"].get<std::string>(), HasSubstr("an index past the end"));
  for (const ClosedLoopRun& run : c.closed_loop) {
    if (run.controller.name != "paper") continue;
    EXPECT_FALSE(fs::exists(fs::path(c.output_dir) / "runs" / (run.id + ".json")))
        << "no record of a run that met a bug";
  }
}

// A budget below the solver's own limit is the limit the run records.
TEST(CampaignRunner, TheIterationLimitIsTheBudgetsWhenLower) {
  const TempDir dir;
  const Campaign c =
      load_campaign(dir.write("c.yaml", testing_support::tiny_campaign(dir.path("out")) +
                                            "    budget: {max_iterations: 3}\n"));
  run_campaign(c, {});
  const Json record =
      read_json_file(fs::path(c.output_dir) / "runs" / (c.closed_loop[0].id + ".json"));
  EXPECT_EQ(record["resolved"]["iteration_limit"], 3);
  EXPECT_EQ(record["resolved"]["solver"]["options"]["max_iterations"], 500);
}

TEST(CampaignRunner, EveryFileParsesBackWithTheDocumentedFields) {
  const TempDir dir;
  const Campaign c = campaign_into(dir, "out");
  run_campaign(c, {.jobs = 2});
  const fs::path out = c.output_dir;
  const Json manifest = read_json_file(out / "manifest.json");
  EXPECT_EQ(manifest["schema_version"], schema::kVersion);
  EXPECT_EQ(manifest["campaign"], "small");
  EXPECT_EQ(manifest["status"], "complete");
  for (const char* key : {"ipopt", "nlopt", "sundials", "ceres", "eigen"}) {
    EXPECT_TRUE(manifest["provenance"]["versions"][key].is_string()) << key;
  }
  for (const char* key : {"git_commit", "build_type", "compiler", "date"}) {
    EXPECT_TRUE(manifest["provenance"][key].is_string()) << key;
  }
  EXPECT_GE(manifest["provenance"]["machine"]["cores"].get<int>(), 1);
  EXPECT_EQ(manifest["config"]["closed_loop_runs"].size(), 10u);

  for (const ClosedLoopRun& run : c.closed_loop) {
    const Json record = read_json_file(out / "runs" / (run.id + ".json"));
    EXPECT_EQ(record["schema_version"], schema::kVersion);
    EXPECT_EQ(record["id"], run.id);
    EXPECT_EQ(record["definition"]["seed"], run.seed);
    EXPECT_EQ(record["steps"], 10);
    // The summary as its record defines it: every field, each readable.
    std::vector<std::string> keys, problems;
    for (const auto& item : record["summary"].items()) keys.push_back(item.key());
    EXPECT_EQ(keys, hst::record::field_names<hst::record::ClosedLoopSummary>());
    hst::record::from_json<hst::record::ClosedLoopSummary>(record["summary"], problems);
    EXPECT_THAT(problems, testing::IsEmpty());
    // The solver's own limit by its own name: sweeps 10 (paper), max_iterations 500.
    EXPECT_EQ(record["resolved"]["iteration_limit"], run.controller.name == "paper" ? 10 : 500);
    EXPECT_NEAR(record["resolved"]["model_natural_frequency_rad_s"].get<double>(), 11.5, 0.05);
    EXPECT_NEAR(record["resolved"]["model_damping_ratio"].get<double>(), 0.0065, 0.0001);
    const auto rows = untimed(out / "runs" / (run.id + ".csv"));
    EXPECT_EQ(rows.size(), 11u);  // header and 10 steps
  }
  EXPECT_EQ(untimed(out / "summary.csv").size(), 11u);

  const ProblemSet set =
      load_problem_set_file(out / "problem_sets" / (c.problem_sets[0].id + ".json"));
  ASSERT_EQ(set.instances.size(), 3u);
  for (const ProblemInstance& p : set.instances) EXPECT_TRUE(std::isfinite(p.best_known_cost));
  for (const OpenLoopRun& run : c.open_loop) {
    const Json record = read_json_file(out / "open_loop" / (run.id + ".json"));
    ASSERT_EQ(record["instances"].size(), 3u);  // random instances: cold starts only
    for (const Json& row : record["instances"]) {
      std::vector<std::string> problems;  // the row as its record reads it
      const auto read = hst::record::from_json<hst::record::OpenLoopRow>(row, problems);
      EXPECT_THAT(problems, testing::IsEmpty());
      EXPECT_EQ(hst::record::to_json(read), row);
      EXPECT_EQ(row["start"], "cold");
      EXPECT_TRUE(row["suboptimality"].is_number());
      EXPECT_GT(row["median_time_s"].get<double>(), 0.0);
      EXPECT_TRUE(row["claimed_converged"].is_boolean());
      EXPECT_TRUE(row["stationarity"].is_number());
      const std::string outcome = row["outcome"];
      EXPECT_TRUE(outcome == "optimal" || outcome == "local_minimum" ||
                  outcome == "premature_stop" || outcome == "no_point")
          << outcome;
      // A verified claim is never a premature stop.
      if (row["status"] == "converged") {
        EXPECT_NE(outcome, "premature_stop");
      }
    }
  }
  // 2 controllers x 3 profiles, one start.
  EXPECT_EQ(untimed(out / "open_loop_summary.csv").size(), 7u);
}

}  // namespace
}  // namespace hst
