// `hstbench` as a user runs it: the JSON it prints, and bad input ending in
// one message naming file and key, exit code 2 and nothing on stdout.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/temp_file.hpp"

namespace hst {
namespace {

using testing::HasSubstr;
using testing_support::kValidInstance;
using testing_support::TempDir;

struct Outcome {
  int exit_code;
  std::string out;
  std::string err;
};

Outcome run(const std::string& arguments) {
  const TempDir dir;
  const std::string out = dir.path("stdout"), err = dir.path("stderr");
  const std::string command =
      std::string(HSTBENCH_EXECUTABLE) + " " + arguments + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  const auto slurp = [](const std::string& file) {
    std::ostringstream text;
    text << std::ifstream(file).rdbuf();
    return text.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

TEST(CommandLine, SolvePrintsTheSolveResultAsJson) {
  const TempDir dir;
  const std::string file = dir.write("instance.yaml", kValidInstance);
  const Outcome o = run("solve " + file + " --option sweeps=3");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json result = nlohmann::json::parse(o.out);
  EXPECT_EQ(result["solver"], "coordinate_newton");
  EXPECT_EQ(result["status"], "completed");
  EXPECT_EQ(result["iterations"], 3);
  EXPECT_EQ(result["u"].size(), 6u);
  EXPECT_EQ(result["max_bound_violation"], 0.0);
  for (const char* key : {"cost", "cost_evaluations", "solve_time_s", "projected_gradient_norm",
                          "gradient_evaluations", "hessian_evaluations"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  EXPECT_EQ(result["instance"]["parameters"]["set"], "rostock_like");
  // The start and every option as the solver ran, defaults included.
  EXPECT_EQ(result["initial_guess"], "zeros");
  EXPECT_GE(result["initial_cost"].get<double>(), result["cost"].get<double>());
  const nlohmann::json& options = result["solver_options"];
  EXPECT_EQ(options["sweeps"], 3);
  EXPECT_EQ(options["perturbation"], 1e-4);
  EXPECT_EQ(options["derivatives"], "central_difference");
  EXPECT_EQ(options["initial_guess"], "zeros");
  EXPECT_EQ(options["step_tolerance"], 0.0);
}

TEST(CommandLine, ShippedExampleInstanceSolves) {
  const Outcome o =
      run(std::string("solve ") + HST_SOURCE_DIR + "/configs/instances/velocity_step.yaml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["status"], "completed");
}

TEST(CommandLine, HelpDescribesTheCommands) {
  const Outcome top = run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("solve"), std::string::npos);
  const Outcome solve = run("solve --help");
  EXPECT_EQ(solve.exit_code, 0);
  EXPECT_NE(solve.out.find("--option"), std::string::npos);
}

TEST(CommandLine, SolversListsCoordinateNewton) {
  const Outcome o = run("solvers");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_NE(o.out.find("coordinate_newton"), std::string::npos);
}

struct BadCall {
  const char* name;
  std::string instance;   // written to instance.yaml; empty: no file
  std::string arguments;  // after "solve FILE"
  std::string expected;   // a substring of stderr
};

void PrintTo(const BadCall& value, std::ostream* out) { *out << value.name; }

class CommandLineRejects : public testing::TestWithParam<BadCall> {};

TEST_P(CommandLineRejects, WithExitCode2AndNoOutput) {
  const BadCall& call = GetParam();
  const TempDir dir;
  const std::string file =
      call.instance.empty() ? dir.path("missing.yaml") : dir.write("instance.yaml", call.instance);
  const Outcome o = run("solve " + file + " " + call.arguments);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_NE(o.err.find(call.expected), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "one line: " << o.err;
}

INSTANTIATE_TEST_SUITE_P(
    BadCalls, CommandLineRejects,
    testing::Values(
        BadCall{"MissingFile", "", "", "missing.yaml: no such file"},
        BadCall{"SyntaxError", "horizon: [3\n", "", "instance.yaml: YAML syntax error"},
        BadCall{"WrongType", std::string(kValidInstance) + "budget: {max_wall_time_s: fast}\n", "",
                "budget.max_wall_time_s (line 10): expected a number, got 'fast'"},
        BadCall{"UnknownSolver", kValidInstance, "--solver ipopt_fast",
                "unknown solver 'ipopt_fast'"},
        BadCall{
            "UnknownOption", kValidInstance, "--option sweps=3",
            "instance.yaml: solver.options.sweps: unknown key 'sweps' (did you mean 'sweeps'?)"},
        BadCall{"IllTypedOption", kValidInstance, "--option sweeps=many",
                "solver.options.sweeps: expected an integer, got 'many'"},
        BadCall{"MalformedOption", kValidInstance, "--option sweeps",
                "--option: expected key=value"},
        BadCall{"NaNOption", kValidInstance, "--option perturbation=.nan",
                "solver.options.perturbation: must be finite"},
        BadCall{"UnknownFlag", kValidInstance, "--fast", "--fast"},
        // stdout stays empty even when Ipopt itself complains about a value.
        BadCall{"OptionIpoptRejects",
                std::string(kValidInstance) +
                    "solver:\n  name: ipopt\n  options:\n    ipopt: {mu_strategy: sideways}\n",
                "", "solver.options.ipopt.mu_strategy (line 13): Ipopt rejected the value"},
        BadCall{"HugeMalformedOption", kValidInstance, "--option " + std::string(100000, 'x'),
                "expected key=value, got 'xxxxxxxxxx"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CommandLine, NoCommandIsAUsageError) {
  const Outcome o = run("");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.out, "");
}

TEST(CommandLine, MessagesSayWhatIsWrongAndStayShort) {
  const Outcome unknown = run("frobnicate x");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown command 'frobnicate'"));
  EXPECT_THAT(run("sovle x").err, HasSubstr("(did you mean 'solve'?)"));
  const TempDir dir;
  EXPECT_THAT(run("solve " + dir.path("")).err, HasSubstr("is a folder, not a file"));
  EXPECT_THAT(run("solve /dev/null").err, HasSubstr("is not a regular file"));
  EXPECT_THAT(run("validate " + dir.path("")).err, HasSubstr("is a folder, not a file"));
  const Outcome long_shard = run("run x.yaml --shard " + std::string(50000, '7'));
  EXPECT_LT(long_shard.err.size(), 300u) << "the value is not echoed whole";
}

TEST(CommandLine, StdoutHoldsOnlyTheJsonResult) {
  const TempDir dir;
  const std::string file = dir.write(
      "i.yaml", std::string(kValidInstance) + "solver: {name: ipopt, options: {print_level: 5}}\n");
  const Outcome o = run("solve " + file);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["solver"], "ipopt");  // Ipopt's own log went to stderr
  EXPECT_THAT(o.err, HasSubstr("Ipopt"));
}

// Six short velocity runs of the paper's solver, one after another.
std::string six_runs_campaign(const TempDir& dir, double duration_s = 20.0) {
  return dir.write("c.yaml",
                   "campaign: six\nseeds: [1, 2, 3, 4, 5, 6]\n"
                   "scenarios:\n  - file: " HST_SOURCE_DIR
                   "/configs/scenarios/velocity_constant.yaml\n"
                   "    set: {duration_s: " +
                       std::to_string(duration_s) +
                       "}\n"
                       "controllers:\n  - {name: paper, solver: coordinate_newton}\n");
}

TEST(CommandLine, ValidateAcceptsTheShippedCampaignsAndRejectsATypo) {
  for (const char* campaign : {"default", "formulation", "euler"}) {
    const Outcome good =
        run(std::string("validate ") + HST_SOURCE_DIR + "/configs/" + campaign + ".yaml");
    EXPECT_EQ(good.exit_code, 0) << campaign << ": " << good.err;
    EXPECT_THAT(good.out, HasSubstr("is valid"));
  }
  const TempDir dir;
  std::string text = "campaign: x\nscenarios:\n  - file: " HST_SOURCE_DIR
                     "/configs/scenarios/velocity_constant.yaml\n"
                     "controllers:\n  - {name: a, solver: nlopt, options: {algoritm: LD_MMA}}\n";
  const Outcome bad = run("validate " + dir.write("bad.yaml", text));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("controllers[0].options.algoritm (line 5): unknown key"));
  EXPECT_EQ(bad.out, "");
}

// A short run, then one 600 times longer (one job: in that order). SIGINT
// is sent once the short run's file appears (polled every 10 ms): the long
// run is then still running unless the signal is delayed by about a second
// in release (ten under the sanitizers), which scheduling alone does not do.
std::string short_then_long_campaign(const TempDir& dir) {
  const std::string scenario =
      "  - file: " HST_SOURCE_DIR "/configs/scenarios/velocity_constant.yaml\n";
  return dir.write("c.yaml", "campaign: short_then_long\nseeds: [1]\nscenarios:\n" + scenario +
                                 "    set: {name: short, duration_s: 0.5, settling_time_s: 0.2}\n" +
                                 scenario +
                                 "    set: {name: long, duration_s: 300}\n"
                                 "controllers:\n  - {name: paper, solver: coordinate_newton}\n"
                                 "experiments:\n  - {name: first, scenarios: [short]}\n"
                                 "  - {name: second, scenarios: [long]}\n");
}

TEST(CommandLine, RunInterruptedByCtrlCResumesToTheEnd) {
  const TempDir dir;
  const std::string campaign = short_then_long_campaign(dir);
  const std::string out = dir.path("results");
  // Start the run, wait (60 s at most) for its first finished run, then send SIGINT.
  const std::string script = std::string(HSTBENCH_EXECUTABLE) + " run " + campaign + " -o " + out +
                             " 2>" + dir.path("log") + " & pid=$!; i=0; " + "while ! ls " + out +
                             "/runs/*.json >/dev/null 2>&1 && [ $i -lt 6000 ]; do sleep 0.01; "
                             "i=$((i+1)); done; kill -INT $pid; wait $pid; echo $? >" +
                             dir.path("rc");
  ASSERT_EQ(std::system(("sh -c '" + script + "'").c_str()), 0);
  int rc = -1;
  std::ifstream(dir.path("rc")) >> rc;
  EXPECT_EQ(rc, 130);
  const auto count = [&] {
    return std::distance(std::filesystem::directory_iterator(out + "/runs"),
                         std::filesystem::directory_iterator{});
  };
  EXPECT_LT(count(), 4);  // a JSON and a CSV per finished run: the short one's only
  EXPECT_EQ(run("run " + campaign + " -o " + out).exit_code, 2);  // no --resume: refused
  const Outcome resumed = run("run " + campaign + " -o " + out + " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(count(), 4);
  EXPECT_THAT(resumed.err, HasSubstr("already done"));
}

// A shell command's exit code, with stdout and stderr in files of `dir`.
int shell(const TempDir& dir, const std::string& script) {
  const std::string command =
      "bash -c '" + script + "' >" + dir.path("sh.out") + " 2>" + dir.path("sh.err");
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CommandLine, AFullDiskStopsRunAndMergeWithExitCode3AndResumeFinishesTheRun) {
  const TempDir dir;
  const std::string campaign = six_runs_campaign(dir, 4.0);
  const std::string out = dir.path("results");
  // No file may grow past 20 KiB (the manifest is smaller, a trajectory larger): as when
  // the disk fills up during the first run.
  const int rc =
      shell(dir, "ulimit -f 20; trap \"\" XFSZ; exec " + std::string(HSTBENCH_EXECUTABLE) +
                     " run " + campaign + " -o " + out);
  std::ostringstream err;
  err << std::ifstream(dir.path("sh.err")).rdbuf();
  EXPECT_EQ(rc, 3) << err.str();
  EXPECT_THAT(err.str(), HasSubstr("cannot write"));
  EXPECT_THAT(err.str(), HasSubstr("rerun with --resume"));
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(out + "/manifest.json"));
  EXPECT_EQ(manifest["status"], "failed");
  for (const auto& entry : std::filesystem::directory_iterator(out + "/runs")) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << "no temporary left";
  }
  const Outcome resumed = run("run " + campaign + " -o " + out + " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(out + "/manifest.json"))["status"], "complete");

  // The same for merge: exit 3, and neither the merged folder nor its staging folder is left.
  const std::string merged = dir.path("merged");
  EXPECT_EQ(shell(dir, "ulimit -f 20; trap \"\" XFSZ; exec " + std::string(HSTBENCH_EXECUTABLE) +
                           " merge -o " + merged + " " + out),
            3);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path(""))) {
    EXPECT_EQ(entry.path().filename().string().find("merged"), std::string::npos) << entry.path();
  }
}

TEST(CommandLine, UnusableOutputsAndLimitsAreRefusedWithExitCode2) {
  const TempDir dir;
  const std::string campaign = six_runs_campaign(dir, 4.0);
  const std::string a_file = dir.write("a_file", "x");
  for (const std::string& arguments :
       {"run " + campaign + " -o " + a_file, "run " + campaign + " -o /proc/hstbench",
        "run " + campaign + " -j 100000", "run " + campaign + " -j 0",
        "merge -o " + a_file + " " + dir.path(""), "run " + campaign + " -o ''",
        "run " + campaign + " --shard ''", "merge -o '' " + dir.path(""),
        "solve " + dir.write("i.yaml", kValidInstance) + " --solver ''"}) {
    const Outcome o = run(arguments);
    EXPECT_EQ(o.exit_code, 2) << arguments << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("hstbench: error: ")) << arguments;
    EXPECT_EQ(o.out, "");
  }
}

// One check for every output path, before any work: run, merge and report
// refuse an unwritable place alike, naming the path asked for (merge once
// started, failed on its first write with exit 3 and named its temporary
// folder).
TEST(CommandLine, EveryCommandRefusesAnUnwritableOutputUpFrontNamingIt) {
  const TempDir dir;
  const std::string results = dir.path("results");
  const std::string campaign = six_runs_campaign(dir, 4.0);
  ASSERT_EQ(run("run " + campaign + " -o " + results).exit_code, 0);
  for (const std::string& arguments :
       {"run " + campaign + " -o /proc/hstbench/out", "merge -o /proc/hstbench/out " + results,
        "report " + results + " -o /proc/hstbench/out"}) {
    const Outcome o = run(arguments);
    EXPECT_EQ(o.exit_code, 2) << arguments << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("hstbench: error: /proc/hstbench/out: cannot write in /proc"))
        << arguments;
  }
}

TEST(CommandLine, ReportRefusesBadTargetsAndAFolderForItsFile) {
  const TempDir dir;
  const std::string results = dir.path("results");
  ASSERT_EQ(run("run " + six_runs_campaign(dir, 4.0) + " -o " + results).exit_code, 0);
  const std::vector<std::string> bad = {"--velocity-target -1",
                                        "--torque-target nan",
                                        "--velocity-target 0",
                                        "-o " + dir.path(""),
                                        "-o ''",
                                        "-o /proc/hstbench/report.html"};
  for (const std::string& arguments : bad) {
    const Outcome o = run("report " + results + " " + arguments);
    EXPECT_EQ(o.exit_code, 2) << arguments << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("hstbench: error: ")) << arguments;
  }
  EXPECT_EQ(run("report " + results + " -o " + dir.path("r.html")).exit_code, 0);
}

TEST(CommandLine, MergeRefusesAMissingShardUnlessAllowed) {
  const TempDir dir;
  const std::string campaign = six_runs_campaign(dir, 4.0);
  for (const char* i : {"1", "3"}) {
    ASSERT_EQ(run("run " + campaign + " --shard " + i + "/3 -o " + dir.path(i)).exit_code, 0);
  }
  const std::string shards = dir.path("1") + " " + dir.path("3");
  const Outcome refused = run("merge -o " + dir.path("m") + " " + shards);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("shard 2 of 3 is missing"));
  EXPECT_FALSE(std::filesystem::exists(dir.path("m")));
  const Outcome partial = run("merge --allow-partial -o " + dir.path("m") + " " + shards);
  EXPECT_EQ(partial.exit_code, 0) << partial.err;
  EXPECT_THAT(partial.err, HasSubstr("merged 2 of 3 shards"));
  EXPECT_THAT(partial.err, HasSubstr("(partial)"));
}

TEST(CommandLine, RunRejectsABadShard) {
  const TempDir dir;
  const Outcome o = run("run " + six_runs_campaign(dir, 3.0) + " --shard 3/2");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.err, HasSubstr("--shard"));
}

std::string slurp_file(const std::filesystem::path& file) {
  std::ostringstream text;
  text << std::ifstream(file).rdbuf();
  return text.str();
}

// The job scripts of `hstbench slurm` (scripts/slurm_test.sh submits them
// to a real cluster): the preparation, an array of K shards reusing the
// prepared sets, a merge of all K, chained by afterok.
TEST(CommandLine, SlurmWritesThePreparationTheArrayAndTheMergeJobs) {
  const TempDir dir;
  const std::string campaign = six_runs_campaign(dir, 3.0);
  const Outcome o = run("slurm " + campaign + " --shards 4 --partition short --time 1:00:00 " +
                        "--cpus-per-task 2 --dry-run -o " + dir.path("study"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.out, "");
  EXPECT_THAT(o.err, HasSubstr("--dry-run: submit with: bash "));
  const std::filesystem::path jobs = dir.path("study") + "/slurm";
  const std::string prepare = slurp_file(jobs / "prepare.sbatch");
  const std::string shards = slurp_file(jobs / "shards.sbatch");
  const std::string merge = slurp_file(jobs / "merge.sbatch");
  const std::string submit = slurp_file(jobs / "submit.sh");
  EXPECT_THAT(prepare, HasSubstr("--problem-sets-only --resume -j 2"));
  for (const std::string* script : {&prepare, &shards, &merge}) {
    EXPECT_THAT(*script, HasSubstr("#SBATCH --partition=short\n#SBATCH --time=1:00:00\n"));
    EXPECT_THAT(*script, HasSubstr("#SBATCH --cpus-per-task=2\n"));
  }
  // sbatch reads directives only above the first command.
  EXPECT_LT(shards.find("#SBATCH --array=1-4\n"), shards.find("set -u"));
  EXPECT_THAT(shards, HasSubstr("--shard \"$SLURM_ARRAY_TASK_ID/4\" --problem-sets-from '"));
  EXPECT_THAT(shards, HasSubstr("if [ \"$status\" -gt 1 ]; then exit \"$status\"; fi"));
  EXPECT_THAT(merge, HasSubstr("/study/shard-3' '"));
  EXPECT_THAT(merge, HasSubstr("/study/shard-4'\n"));
  EXPECT_THAT(submit, HasSubstr("--dependency=afterok:${prepare%%;*}"));
  EXPECT_THAT(submit, HasSubstr("--dependency=afterok:${shards%%;*}"));

  EXPECT_EQ(run("slurm " + campaign + " --shards 0 --dry-run").exit_code, 2);
  const Outcome spaced = run("slurm " + campaign + " --shards 2 --partition 'a b' --dry-run");
  EXPECT_EQ(spaced.exit_code, 2);
  EXPECT_THAT(spaced.err, HasSubstr("--partition"));
}

// The preparation builds the problem sets and runs nothing else; a shard
// given the prepared folder copies the set instead of building it, and a
// folder without it is refused.
TEST(CommandLine, ShardsReuseThePreparedProblemSets) {
  const TempDir dir;
  const std::string campaign =
      dir.write("p.yaml", "campaign: prepared\nseeds: [1]\nscenarios:\n  - file: " HST_SOURCE_DIR
                          "/configs/scenarios/velocity_constant.yaml\n    set: {duration_s: 0.2, "
                          "settling_time_s: 0.1}\n"
                          "controllers:\n  - {name: newton, solver: projected_newton}\n"
                          "open_loop:\n  repeats: 1\n  problem_sets:\n    - {name: random, random: "
                          "{count: 2, seed: 5}}\n");
  const Outcome prepared = run("run " + campaign + " --problem-sets-only -o " + dir.path("p"));
  ASSERT_EQ(prepared.exit_code, 0) << prepared.err;
  EXPECT_THAT(prepared.err, HasSubstr("1 finished (0 not ok), 0 already done, of 1"));
  EXPECT_FALSE(std::filesystem::exists(dir.path("p") + "/runs"));
  const Outcome shard =
      run("run " + campaign + " --problem-sets-from " + dir.path("p") + " -o " + dir.path("s"));
  ASSERT_EQ(shard.exit_code, 0) << shard.err;
  EXPECT_THAT(shard.err, HasSubstr("2 finished (0 not ok), 1 already done, of 3"));
  EXPECT_THAT(shard.err, testing::Not(HasSubstr("problem set random")));
  const Outcome empty = run("run " + campaign + " --problem-sets-from " + dir.path("s") +
                            "/runs -o " + dir.path("t"));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_THAT(empty.err, HasSubstr("--problem-sets-from"));
  EXPECT_THAT(empty.err, HasSubstr("prepare it with run --problem-sets-only"));
}

}  // namespace
}  // namespace hst
