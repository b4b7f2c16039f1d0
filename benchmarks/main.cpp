// hstbench: the command line. Bad input of any kind ends in one message on
// stderr and exit code 2, before anything is printed on stdout.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "benchmarks/instance_file.hpp"
#include "benchmarks/result_json.hpp"
#include "solvers/registry.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitSolveFailed = 1;

YAML::Node with_overrides(YAML::Node options, const std::vector<std::string>& overrides) {
  YAML::Node merged = options.IsMap() ? YAML::Clone(options) : YAML::Node(YAML::NodeType::Map);
  for (const std::string& entry : overrides) {
    const auto equals = entry.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw hst::ConfigError("--option", "expected key=value, got '" + entry + "'");
    }
    // A plain scalar node (no source line): the value came from the command line.
    merged[entry.substr(0, equals)] = YAML::Node(entry.substr(equals + 1));
  }
  return merged;
}

int run_solve(const std::string& file, const std::string& solver_name,
              const std::vector<std::string>& overrides) {
  hst::OcpInstance instance = hst::load_instance_file(file);
  const std::string name = solver_name.empty() ? instance.solver_name : solver_name;
  // The file's options belong to the file's solver.
  const YAML::Node file_options =
      name == instance.solver_name ? instance.solver_options : YAML::Node();
  std::unique_ptr<hst::Solver> solver;
  try {
    solver = hst::make_solver(name, with_overrides(file_options, overrides));
  } catch (const hst::ConfigError& e) {
    throw hst::ConfigError(file, e.what());
  }
  const hst::Ocp ocp(instance.definition);
  const hst::SolveResult result = solver->solve(ocp, instance.initial_guess, instance.budget);
  nlohmann::ordered_json out = hst::to_json(result);
  out["instance"] = hst::describe(instance.definition);
  out["instance"]["file"] = file;
  std::cout << out.dump(2) << "\n";
  return hst::is_success(result.status) ? 0 : kExitSolveFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hstbench: benchmarks NMPC optimisers on the hydrostatic transmission problem of\n"
      "Dang and Aschemann (coordinate-wise Newton-Raphson NMPC)."};
  app.require_subcommand(1);

  std::string file;
  std::string solver_name;
  std::vector<std::string> overrides;
  CLI::App* solve = app.add_subcommand(
      "solve",
      "Solve one OCP instance (one NMPC step, 2N inputs) and print the SolveResult as JSON.\n"
      "Exit codes: 0 solved, 1 the solver reported a failure status, 2 bad input.");
  solve->add_option("INSTANCE", file, "OCP instance file (YAML, see docs/instance-format.md)")
      ->required();
  solve->add_option("--solver", solver_name,
                    "solver name, overrides the file's solver.name; the file's solver.options then "
                    "apply only if it names the same solver (see 'hstbench solvers')");
  solve
      ->add_option("--option", overrides,
                   "solver option key=value, overrides the file's solver.options (repeatable)")
      ->type_name("KEY=VALUE");

  CLI::App* solvers = app.add_subcommand("solvers", "List the registered solvers.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hstbench: error: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }

  try {
    if (solvers->parsed()) {
      for (const hst::SolverEntry& entry : hst::registered_solvers()) {
        std::cout << entry.name << "\t" << entry.summary << "\n";
      }
      return 0;
    }
    return run_solve(file, solver_name, overrides);
  } catch (const hst::ConfigError& e) {
    std::cerr << "hstbench: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}
