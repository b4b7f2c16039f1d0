// Instructions per solve, counted by valgrind's callgrind: a measure of a
// solver's cost that the machine's load does not move (timing medians move
// by 10 to 30 % between runs here). The cases are the solver benchmark's
// (benchmark_cases.hpp): every back end on its four instances, cold and
// warm, and the horizon set with projected_newton's steps and Ipopt; and,
// per instance, the harvested problem sets of benchmarks/problem_sets/
// (N = 5, 40 and 160, cold and warm), whose median, p90 and max show the
// worst case beside the typical one. The baseline file
// (benchmarks/instruction_counts.json) holds each instance of the first two
// groups in the input format (docs/instance-format.md, the warm start as
// its initial_guess), the problem sets by file name, and each case's count,
// so that a check rebuilds exactly what was counted.
// scripts/instruction_counts.sh runs the three commands:
//
//   init FILE           the cases and instances, without counts (Ipopt
//                       builds the warm starts)
//   measure FILE        under callgrind: each case solved once to size its
//                       storage, then once counted (callgrind collects only
//                       inside do_solve, the back end's own work), the count
//                       dumped under the case's name; --solves OUT writes
//                       each case's iterations and status
//   compare FILE DIR    the dumps against the file: exit 1 when a case's
//                       count rose by more than the file's tolerance, or
//                       is missing; --update writes the counts instead;
//                       then each problem set's median, p90 and max (with
//                       the iterations of --solves OUT)
//
// --ci restricts measure and compare to the cases marked "ci", --filter
// REGEX to the cases whose name it matches (like --benchmark_filter).
#include <valgrind/callgrind.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>

#include "benchmarks/benchmark_cases.hpp"
#include "config/campaign_file.hpp"
#include "config/instance_file.hpp"
#include "config/problem_set_file.hpp"
#include "config/solver_options_file.hpp"
#include "config/yaml_map.hpp"
#include "core/config_error.hpp"
#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kDefaultTolerance = 0.03;

// The cases CI counts: projected_newton on every instance and start at
// N = 5, its Riccati step at N = 40 and 160, and one case of each other
// back end, about a minute under callgrind.
bool in_ci_subset(const std::string& config, const std::string& instance) {
  if (config == "projected_newton" || config == "projected_newton_exact") {
    return instance.find("_N") == std::string::npos || instance == "velocity_transition_N40" ||
           instance == "velocity_transition_N160";
  }
  return instance == "velocity_transition";
}

// The harvested problem sets (benchmarks/problem_sets/harvest.yaml), by
// file name beside the baseline; CI counts the default configuration and
// its single precision on the first two (N = 160 takes minutes under
// callgrind). The Gauss-Newton configuration is the default before the
// hybrid Hessian, for comparison.
struct TailSet {
  const char* name;
  bool ci;
};
constexpr TailSet kTailSets[] = {
    {"harvested_N5", true}, {"harvested_N40", true}, {"harvested_N160", false}};
const std::vector<SolverConfig> kTailConfigs = {
    {"projected_newton", "projected_newton", "{}"},
    {"projected_newton_gauss_newton", "projected_newton", "{hessian: gauss_newton}"},
    {"projected_newton_single", "projected_newton", "{precision: single}"},
};
bool tail_config_in_ci(const SolverConfig& config) {
  return config.label == std::string("projected_newton") ||
         config.label == std::string("projected_newton_single");
}

Json case_json(const std::string& group, const SolverConfig& config, const std::string& instance,
               const char* start) {
  return Json{{"name", group + config.label + "/" + instance + "/" + start},
              {"solver", config.solver},
              {"options", yaml_to_json(YAML::Load(config.options))},
              {"instance", instance},
              {"start", start},
              {"ci", in_ci_subset(config.label, instance)},
              {"instructions", nullptr}};
}

// Each instance into the file, and each configuration on it cold and warm.
void add_cases(const std::string& group, const std::vector<Instance>& set,
               const std::vector<SolverConfig>& configs, Json& file) {
  for (const Instance& instance : set) {
    file["instances"][instance.name] =
        to_instance_json(instance.ocp.definition(), instance.warm_start);
    for (const SolverConfig& config : configs) {
      for (const char* start : {"cold", "warm"}) {
        file["cases"].push_back(case_json(group, config, instance.name, start));
      }
    }
  }
}

constexpr std::string_view kTailGroup = "tail/";

std::string problem_set_file(const std::string& set) { return "problem_sets/" + set + ".json"; }

// Each instance of each harvested set, cold and warm, as "tail/CONFIG/SET/I/START".
void add_tail_cases(const std::filesystem::path& folder, Json& file) {
  for (const TailSet& set : kTailSets) {
    file["problem_sets"][set.name] = problem_set_file(set.name);
    const std::size_t size =
        load_problem_set_file((folder / problem_set_file(set.name)).string()).instances.size();
    for (const SolverConfig& config : kTailConfigs) {
      for (std::size_t i = 0; i < size; ++i) {
        for (const char* start : {"cold", "warm"}) {
          Json c = case_json(std::string(kTailGroup), config,
                             std::string(set.name) + "/" + std::to_string(i), start);
          c["problem_set"] = set.name;
          c["index"] = i;
          c["ci"] = set.ci && tail_config_in_ci(config);
          file["cases"].push_back(std::move(c));
        }
      }
    }
  }
}

Json initial_baseline(const std::filesystem::path& folder) {
  Json file{{"about",
             "Instructions per solve (callgrind, do_solve only, after one solve that sizes the "
             "solver's storage). Written by scripts/instruction_counts.sh --update; checked by "
             "scripts/instruction_counts.sh --ci (docs/findings.md, Benchmarks)."},
            {"tolerance", kDefaultTolerance},
            {"instances", Json::object()},
            {"cases", Json::array()}};
  add_cases("", instances(), kConfigs, file);
  std::vector<SolverConfig> horizon_configs = kHorizonConfigs;
  horizon_configs.push_back({"ipopt", "ipopt", "{}"});
  add_cases("horizon/", horizon_instances(), horizon_configs, file);
  add_tail_cases(folder, file);
  return file;
}

Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cannot be read");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw ConfigError(path, e.what());
  }
}

void write_json(const std::string& path, const Json& json) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary);
    out << std::setw(1) << json << "\n";
    if (!out) throw ConfigError(path, "cannot be written");
  }
  std::filesystem::rename(temporary, path);
}

// The cases a command works on: the CI subset with ci_only, and those whose
// name matches filter.
struct Selection {
  bool ci_only = false;
  std::string filter = ".*";
  bool contains(const Json& c) const {
    return (!ci_only || c.at("ci").get<bool>()) &&
           std::regex_search(c.at("name").get<std::string>(), std::regex(filter));
  }
};

// A case's problem: an instance of the baseline file's own, or one of a
// harvested set's.
struct Problem {
  OcpDefinition definition;
  std::optional<Eigen::VectorXd> warm_start;
};

class Problems {
 public:
  Problems(const Json& baseline, const std::filesystem::path& folder) {
    for (const auto& [name, definition] : baseline.at("instances").items()) {
      OcpInstance instance = parse_instance(YAML::Load(definition.dump()));
      named_.emplace(name, Problem{instance.definition, instance.initial_guess});
    }
    const Json sets = baseline.value("problem_sets", Json::object());
    for (const auto& [name, file] : sets.items()) {
      for (ProblemInstance& p :
           load_problem_set_file((folder / file.get<std::string>()).string()).instances) {
        sets_[name].push_back(Problem{std::move(p.definition), std::move(p.warm_start)});
      }
    }
  }
  const Problem& of(const Json& c) const {
    if (!c.contains("problem_set")) return named_.at(c.at("instance"));
    return sets_.at(c.at("problem_set")).at(c.at("index").get<std::size_t>());
  }

 private:
  std::map<std::string, Problem> named_;
  std::map<std::string, std::vector<Problem>> sets_;
};

// Solves every case of the selection twice, the second time counted and
// dumped under its name; into `solves` each one's iterations and status. A
// solve that does not succeed is counted all the same (some back ends fail
// on some cases; the benchmark shows which) and named on stderr.
Json measure(const Json& baseline, const Problems& problems, const Selection& selection) {
  Json solves = Json::object();
  int unsuccessful = 0, done = 0;
  for (const Json& c : baseline.at("cases")) {
    if (!selection.contains(c)) continue;
    const std::string name = c.at("name");
    const Problem& problem = problems.of(c);
    const Ocp ocp(problem.definition);
    const auto solver = make_solver(c.at("solver"), YAML::Load(c.at("options").dump()));
    std::optional<Eigen::VectorXd> start;
    if (c.at("start") == "warm") start = problem.warm_start;
    solver->solve(ocp, start);
    CALLGRIND_ZERO_STATS;
    const SolveResult result = solver->solve(ocp, start);
    CALLGRIND_DUMP_STATS_AT(name.c_str());
    solves[name] = {{"iterations", result.iterations}, {"status", to_string(result.status)}};
    if (++done % 100 == 0) std::cerr << done << " cases counted\n";
    if (!is_success(result.status)) {
      std::cerr << name << ": " << result.message << " (counted)\n";
      ++unsuccessful;
    }
  }
  std::cerr << done << " cases counted, " << unsuccessful << " of them unsuccessful solves\n";
  return solves;
}

// Each dump's case name and instruction count, from callgrind's files in dir.
std::map<std::string, long long> read_dumps(const std::string& dir) {
  static const std::string kTrigger = "desc: Trigger: Client Request: ";
  std::map<std::string, long long> counts;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path());
    std::string line, name;
    long long count = -1;
    while (std::getline(in, line)) {
      if (line.rfind(kTrigger, 0) == 0) name = line.substr(kTrigger.size());
      if (line.rfind("totals: ", 0) == 0 || (count < 0 && line.rfind("summary: ", 0) == 0)) {
        count = std::stoll(line.substr(line.find(' ') + 1));
      }
    }
    if (!name.empty() && count >= 0) counts[name] = count;
  }
  return counts;
}

// Prints each case's count against the baseline; returns the cases that
// rose by more than the tolerance or were not counted.
int compare(Json& baseline, const std::map<std::string, long long>& counts,
            const Selection& selection, bool update) {
  const double tolerance = baseline.value("tolerance", kDefaultTolerance);
  int failures = 0;
  std::cout << std::left << std::setw(64) << "case" << std::right << std::setw(14) << "baseline"
            << std::setw(14) << "now" << std::setw(9) << "ratio"
            << "\n";
  for (Json& c : baseline.at("cases")) {
    if (!selection.contains(c)) continue;
    const std::string name = c.at("name");
    const auto found = counts.find(name);
    std::cout << std::left << std::setw(64) << name << std::right << std::setw(14)
              << (c.at("instructions").is_null() ? std::string("-") : c.at("instructions").dump());
    if (found == counts.end()) {
      std::cout << std::setw(14) << "missing"
                << "\n";
      ++failures;
      continue;
    }
    std::cout << std::setw(14) << found->second;
    if (!c.at("instructions").is_null()) {
      const double ratio = found->second / c.at("instructions").get<double>();
      const bool rose = ratio > 1.0 + tolerance;
      std::cout << std::setw(9) << std::fixed << std::setprecision(3) << ratio
                << (rose && !update ? "  ROSE" : "");
      failures += rose && !update;
    } else if (!update) {
      ++failures;  // a case without a baseline count cannot pass
    }
    std::cout << "\n";
    if (update) c["instructions"] = found->second;
  }
  return failures;
}

// Per harvested set, configuration and start: the median, p90 and max
// (lower empirical quantiles, results/schema.hpp) of the counts and, where
// `solves` has them, of the iterations. The worst case beside the typical.
void print_tail(const Json& baseline, const std::map<std::string, long long>& counts,
                const Json& solves, const Selection& selection) {
  struct Samples {
    std::vector<double> instructions, iterations;
  };
  std::map<std::string, Samples> groups;  // "CONFIG SET START", from "tail/CONFIG/SET/I/START"
  for (const Json& c : baseline.at("cases")) {
    const std::string name = c.at("name");
    if (!c.contains("problem_set") || !selection.contains(c) || !counts.count(name)) continue;
    const std::size_t after = kTailGroup.size();
    const std::string config = name.substr(after, name.find('/', after) - after);
    Samples& samples = groups[config + " " + c.at("problem_set").get<std::string>() + " " +
                              c.at("start").get<std::string>()];
    samples.instructions.push_back(static_cast<double>(counts.at(name)));
    if (solves.contains(name)) samples.iterations.push_back(solves[name].at("iterations"));
  }
  if (groups.empty()) return;
  std::cout << "\nharvested sets (configuration, set, start): instructions median / p90 / max "
               "(max over median), iterations median / p90 / max\n"
            << std::defaultfloat;
  for (auto& [group, samples] : groups) {
    std::cout << group;
    for (std::vector<double>* v : {&samples.instructions, &samples.iterations}) {
      if (v->empty()) continue;
      std::sort(v->begin(), v->end());
      const double median = stats::quantile_of_sorted(*v, 0.5);
      std::cout << "  " << std::setprecision(4) << median << " / "
                << stats::quantile_of_sorted(*v, 0.9) << " / " << v->back();
      if (v == &samples.instructions) {
        std::cout << " (" << std::setprecision(3) << v->back() / median << "x)";
      }
    }
    std::cout << "\n";
  }
}

// compare: the counts against the baseline, then the harvested sets' tails;
// exit 1 when a count rose or is missing (--update writes them instead).
int run_compare(const std::string& file, Json& baseline, const std::string& dumps,
                const std::string& solves_file, const Selection& selection, bool update) {
  const std::map<std::string, long long> counts = read_dumps(dumps);
  const int failures = compare(baseline, counts, selection, update);
  print_tail(baseline, counts, solves_file.empty() ? Json::object() : read_json(solves_file),
             selection);
  if (update) {
    write_json(file, baseline);
    return 0;
  }
  const int percent = static_cast<int>(std::lround(100.0 * baseline.value("tolerance", 0.03)));
  if (failures == 0) {
    std::cout << "every count within " << percent << " % of the baseline\n";
    return 0;
  }
  std::cout << failures << " counts rose by more than " << percent
            << " % or are missing: if the change is meant to be slower, run "
               "scripts/instruction_counts.sh --update and commit "
               "benchmarks/instruction_counts.json\n";
  return 1;
}

}  // namespace
}  // namespace hst

int main(int argc, char** argv) {
  CLI::App app{"Instructions per solve under valgrind's callgrind, against a baseline file."};
  app.require_subcommand(1);
  std::string file, dumps;
  hst::Selection selection;
  bool update = false;
  CLI::App* init = app.add_subcommand("init", "Write the cases and instances, without counts.");
  init->add_option("file", file, "baseline file")->required();
  CLI::App* measure = app.add_subcommand(
      "measure", "Count every case under callgrind (scripts/instruction_counts.sh runs it).");
  measure->add_option("file", file, "baseline file")->required();
  CLI::App* compare =
      app.add_subcommand("compare",
                         "Compare callgrind's dumps with the baseline. Exit codes: 0 "
                         "within tolerance, 1 a count rose or is missing.");
  compare->add_option("file", file, "baseline file")->required();
  compare->add_option("dumps", dumps, "callgrind's output folder")->required();
  compare->add_flag("--update", update, "write the counts into the baseline file");
  for (CLI::App* command : {measure, compare}) {
    command->add_flag("--ci", selection.ci_only, "only the cases marked ci");
    command->add_option("--filter", selection.filter, "only the cases whose name matches REGEX");
  }
  std::string solves;
  measure->add_option("--solves", solves, "write each case's iterations and status (JSON)");
  compare->add_option("--solves", solves, "read measure's --solves file for the iterations");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::filesystem::path folder = std::filesystem::path(file).parent_path();
    if (init->parsed()) {
      hst::write_json(file, hst::initial_baseline(folder));
      return 0;
    }
    hst::Json baseline = hst::read_json(file);
    if (!measure->parsed()) {
      return hst::run_compare(file, baseline, dumps, solves, selection, update);
    }
    if (!RUNNING_ON_VALGRIND) {
      std::cerr << "measure counts only under valgrind --tool=callgrind: run "
                   "scripts/instruction_counts.sh\n";
      return 2;
    }
    const hst::Json results = hst::measure(baseline, hst::Problems(baseline, folder), selection);
    if (!solves.empty()) hst::write_json(solves, results);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hst_instruction_counts: " << e.what() << "\n";
    return 2;
  }
}
