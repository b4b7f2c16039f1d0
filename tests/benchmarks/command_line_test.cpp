// `hstbench` as a user runs it: the JSON it prints, and bad input ending in
// one message naming file and key, exit code 2 and nothing on stdout.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "temp_file.hpp"

namespace hst {
namespace {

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
        BadCall{"UnknownFlag", kValidInstance, "--fast", "--fast"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CommandLine, NoCommandIsAUsageError) {
  const Outcome o = run("");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.out, "");
}

}  // namespace
}  // namespace hst
