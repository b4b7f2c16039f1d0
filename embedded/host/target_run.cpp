#include "embedded/host/target_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "config/problem_set_file.hpp"
#include "core/config_error.hpp"
#include "core/text.hpp"
#include "embedded/instance_blob.hpp"
#include "solvers/convergence_check.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;

// The time figures take one instruction a cycle at these clocks: a lower
// bound (QEMU counts instructions, not cycles).
const std::array<TargetSpec, 2> kTargets = {{
    {"cortex-m4f", "mps2-an386", 168e6, "single precision"},
    {"cortex-m7", "mps2-an500", 400e6, "double precision"},
}};

// The largest share of Ts a solve may take: the estimator, I/O and the
// rest of the control task need the other half.
constexpr double kShareOfTs = 0.5;
// Double answers equal the host build's J to this relative difference.
constexpr double kHostEqual = 1e-9;
// Except the paper's method's: newlib and glibc round sin and tan apart in
// the last bit, and eq. 15's second difference multiplies that by J / du^2
// (1e8 J at du = 1e-4) at every element of ten sweeps that do not converge;
// in float, du is 1.5e-2 and the rounding 2^29 times coarser. Measured on
// the default campaign's harvested set: up to 3.6e-7 (M7) and 6.7e-4.
constexpr double kSweepsEqual[2] = {1e-6, 1e-2};  // double, single

InstanceRecord to_record(const ProblemInstance& instance) {
  const OcpDefinition& d = instance.definition;
  InstanceRecord r{};
  int i = 0;
  HstParameters p = d.parameters;
  for_each_parameter(p, [&](const char*, double& value) { r.parameters[i++] = value; });
  r.objective = static_cast<double>(d.cost.objective);
  r.pressure_term = static_cast<double>(d.cost.pressure_term);
  r.pressure_unit = static_cast<double>(d.cost.pressure_unit);
  r.discretisation = static_cast<double>(d.discretisation);
  const CostWeights& w = d.cost.weights;
  const double weights[7] = {w.w1, w.w2, w.w3, w.w4, w.p, w.w_du_M, w.w_du_P};
  std::copy(weights, weights + 7, r.weights);
  r.horizon = d.horizon;
  r.sampling_time_s = d.sampling_time_s;
  r.omega_P = d.exogenous.omega_P;
  r.q_U = d.exogenous.q_U;
  r.tau_U = d.exogenous.tau_U;
  for (int k = 0; k < 4; ++k) r.x0[k] = d.x0[k];
  r.previous_input[0] = d.previous_input[0];
  r.previous_input[1] = d.previous_input[1];
  for (int k = 0; k < d.horizon; ++k) r.reference[k] = d.reference[k];
  const Eigen::VectorXd guess = instance.warm_start.value_or(Eigen::VectorXd::Zero(2 * d.horizon));
  for (int k = 0; k < 2 * d.horizon; ++k) r.initial_guess[k] = guess[k];
  return r;
}

// The instances of the folder's problem sets with the first set's horizon
// (the harness takes one horizon a run), at most `limit` a set.
std::vector<ProblemInstance> load_instances(const fs::path& results, int limit) {
  std::vector<fs::path> files;
  if (fs::is_directory(results / "problem_sets")) {
    for (const auto& entry : fs::directory_iterator(results / "problem_sets")) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw std::runtime_error(results.string() + " has no problem sets (problem_sets/*.json)");
  }
  std::vector<ProblemInstance> out;
  for (const fs::path& file : files) {
    const ProblemSet set = load_problem_set_file(file.string());
    int taken = 0;
    for (const ProblemInstance& instance : set.instances) {
      const int N = instance.definition.horizon;
      if (N > kMaxHorizon || (!out.empty() && N != out.front().definition.horizon)) continue;
      if (limit > 0 && taken == limit) break;
      out.push_back(instance);
      ++taken;
    }
  }
  if (out.empty()) throw std::runtime_error("no problem set has a horizon of at most 10");
  return out;
}

void write_instances(const fs::path& file, const std::vector<ProblemInstance>& instances) {
  std::ofstream out(file, std::ios::binary);
  InstancesHeader header;
  header.count = static_cast<double>(instances.size());
  out.write(reinterpret_cast<const char*>(&header), sizeof header);
  for (const ProblemInstance& instance : instances) {
    const InstanceRecord record = to_record(instance);
    out.write(reinterpret_cast<const char*>(&record), sizeof record);
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

// The harness under QEMU, in `dir` (its semihosting files are relative).
void run_harness(const TargetSpec& target, const TargetRunOptions& options, const fs::path& dir) {
  const std::string command = "cd " + shell_quoted(dir.string()) + " && timeout " +
                              std::to_string(options.timeout_s) + " " + options.qemu + " -M " +
                              target.machine +
                              " -nographic -monitor none -serial none -icount shift=0"
                              " -semihosting-config enable=on,target=native -kernel " +
                              shell_quoted(fs::absolute(options.elf).string());
  const int status = std::system(command.c_str());
  if (status != 0) {
    throw std::runtime_error("the harness failed under QEMU (" + command + "): status " +
                             std::to_string(status));
  }
}

struct Answers {
  AnswersHeader header;
  std::vector<AnswerRecord> records;
};

Answers read_answers(const fs::path& file, std::size_t expected) {
  std::ifstream in(file, std::ios::binary);
  Answers a;
  in.read(reinterpret_cast<char*>(&a.header), sizeof a.header);
  if (!in || a.header.magic != kAnswersMagic || a.header.version != kVersion ||
      a.header.count != static_cast<double>(expected)) {
    throw std::runtime_error(file.string() + " is not the harness's answers for this set");
  }
  a.records.resize(expected);
  in.read(reinterpret_cast<char*>(a.records.data()),
          static_cast<std::streamsize>(expected * sizeof(AnswerRecord)));
  if (!in) throw std::runtime_error(file.string() + " is truncated");
  return a;
}

struct Checked {
  AnswerRecord answer;
  double instructions = 0.0;
  double cost = 0.0, host_cost = 0.0;
  bool passed = false;
  std::string detail;
};

SolveResult host_solve(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a) {
  const bool single = a.single != 0.0, warm = a.warm != 0.0;
  const Precision precision = single ? Precision::kSingle : Precision::kDouble;
  std::optional<Eigen::VectorXd> guess;
  if (warm) guess = instance.warm_start.value_or(Eigen::VectorXd::Zero(ocp.num_variables()));
  if (static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton) {
    CoordinateNewton sweeps(
        {.sweeps = 10,
         .initial_guess = warm ? InitialGuess::kWarmStart : InitialGuess::kZeros,
         .precision = precision});
    return sweeps.solve(ocp, guess);
  }
  ProjectedNewton newton({.precision = precision});
  return newton.solve(ocp, guess);
}

// projected_newton's double answers against the host build's J, its float
// ones by the double verification of their claim; the paper's method
// (which claims nothing) against the host's sweeps in the same precision.
Checked check_answer(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a,
                     double per_tick) {
  Checked c;
  c.answer = a;
  c.instructions = a.ticks * per_tick;
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(a.u, ocp.num_variables());
  const SolveResult host = host_solve(ocp, instance, a);
  c.host_cost = host.cost;
  Eigen::VectorXd g;
  c.cost = ocp.cost_gradient(u, g);
  const double difference = std::abs(c.cost - c.host_cost) / std::abs(c.host_cost);
  const auto status = static_cast<SolveStatus>(a.status);
  if (!u.allFinite() || !std::isfinite(c.cost) || ocp.max_bound_violation(u) > 0.0) {
    c.detail = "not a finite point in the box";
  } else if (a.mallocs > 0.0) {
    c.detail = "the solve called malloc";
  } else if (static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton) {
    c.passed = difference <= kSweepsEqual[a.single != 0.0] && status == host.status;
    c.detail = "J differs from the host's sweeps by " + std::to_string(difference) + " |J|";
  } else if (a.single == 0.0) {
    c.passed = difference <= kHostEqual && status == host.status;
    c.detail = "J differs from the host's by " + std::to_string(difference) + " |J|";
  } else {
    const double threshold = verified_decrease_threshold(Precision::kSingle, kVerifiedDecrease);
    const VerificationResult v = verify_stationarity(ocp, u, g, c.cost, threshold);
    c.passed = status == SolveStatus::kConverged && v.verified();
    c.detail = "verified decrease " + std::to_string(v.relative_decrease) + " |J|";
  }
  return c;
}

std::string configuration_name(const AnswerRecord& a) {
  return std::string(static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton
                         ? "coordinate_newton"
                         : "projected_newton") +
         (a.single != 0.0 ? " single" : " double") + (a.warm != 0.0 ? " warm" : " cold");
}

void write_csv(const fs::path& file, const std::vector<ProblemInstance>& instances,
               const std::vector<Checked>& checked) {
  std::ofstream out(file);
  out << "instance,source,solver,precision,start,status,iterations,instructions,mallocs,cost,"
         "host_cost,check,detail\n";
  out.precision(17);
  for (const Checked& c : checked) {
    const AnswerRecord& a = c.answer;
    const auto index = static_cast<std::size_t>(a.instance);
    out << index << ",\"" << instances[index].source << "\","
        << (a.solver == 0.0 ? "coordinate_newton" : "projected_newton") << ","
        << (a.single != 0.0 ? "single" : "double") << "," << (a.warm != 0.0 ? "warm" : "cold")
        << "," << to_string(static_cast<SolveStatus>(a.status)) << "," << a.iterations << ","
        << c.instructions << "," << a.mallocs << "," << c.cost << "," << c.host_cost << ","
        << (c.passed ? "ok" : "failed") << ",\"" << c.detail << "\"\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::ordered_json configurations(const std::vector<Checked>& checked, double clock_hz,
                                      double Ts) {
  std::map<std::string, std::vector<const Checked*>> by_name;
  for (const Checked& c : checked) by_name[configuration_name(c.answer)].push_back(&c);
  nlohmann::ordered_json out = nlohmann::json::array();
  for (const auto& [name, rows] : by_name) {
    std::vector<double> instructions;
    double iterations = 0, mallocs = 0;
    int passed = 0, converged = 0;
    for (const Checked* c : rows) {
      instructions.push_back(c->instructions);
      iterations = std::max(iterations, c->answer.iterations);
      mallocs = std::max(mallocs, c->answer.mallocs);
      passed += c->passed;
      converged += static_cast<SolveStatus>(c->answer.status) == SolveStatus::kConverged;
    }
    const double worst = *std::max_element(instructions.begin(), instructions.end());
    out.push_back({{"configuration", name},
                   {"solves", rows.size()},
                   {"passed", passed},
                   {"converged", converged},
                   {"median_instructions", median(instructions)},
                   {"max_instructions", worst},
                   {"max_iterations", iterations},
                   {"max_mallocs_in_a_solve", mallocs},
                   {"max_time_s", worst / clock_hz},
                   {"fits", worst / clock_hz <= kShareOfTs * Ts}});
  }
  return out;
}

// text, data and bss of the ELF, by the toolchain's size tool.
std::array<double, 3> section_sizes(const TargetRunOptions& options) {
  const std::string command = options.size_tool + " -B " + shell_quoted(options.elf.string());
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  char line[512];
  std::string text;
  while (std::fgets(line, sizeof line, pipe)) text += line;
  pclose(pipe);
  std::istringstream in(text.substr(text.find('\n') + 1));
  std::array<double, 3> sizes{};
  if (!(in >> sizes[0] >> sizes[1] >> sizes[2])) {
    throw std::runtime_error("cannot read the sizes of " + options.elf.string());
  }
  return sizes;
}

// Ticks to instructions by the first loop; the second must agree to 1 %.
double instructions_per_tick(const AnswersHeader& h) {
  const double first = h.calibration_instructions[0] / h.calibration_ticks[0];
  const double second = h.calibration_instructions[1] / h.calibration_ticks[1];
  if (!(std::abs(second / first - 1.0) <= 0.01)) {
    throw std::runtime_error("the calibration loops disagree: " + std::to_string(first) + " and " +
                             std::to_string(second) + " instructions a tick");
  }
  return first;
}

nlohmann::ordered_json summary_json(const TargetSpec& target, const TargetRunOptions& options,
                                    const Answers& answers, const std::vector<Checked>& checked,
                                    double Ts) {
  const AnswersHeader& h = answers.header;
  const std::array<double, 3> sizes = section_sizes(options);
  int passed = 0;
  for (const Checked& c : checked) passed += c.passed;
  return {
      {"target", target.name},
      {"qemu_machine", target.machine},
      {"fpu", target.fpu},
      {"clock_hz", target.clock_hz},
      {"time_basis", "one instruction a cycle at clock_hz: a lower bound"},
      {"sampling_time_s", Ts},
      {"share_of_ts", kShareOfTs},
      {"answers", checked.size()},
      {"passed", passed},
      {"calibration",
       {{"instructions_per_tick", instructions_per_tick(h)},
        {"loops",
         {{{"instructions", h.calibration_instructions[0]}, {"ticks", h.calibration_ticks[0]}},
          {{"instructions", h.calibration_instructions[1]}, {"ticks", h.calibration_ticks[1]}}}}}},
      {"memory",
       {{"flash_bytes", sizes[0] + sizes[1]},
        {"static_ram_bytes", sizes[1] + sizes[2]},
        {"heap_bytes", h.heap_bytes_at_end},
        {"peak_stack_bytes", h.peak_stack_bytes},
        {"sbrk_calls_after_setup", h.sbrk_after_setup}}},
      {"configurations", configurations(checked, target.clock_hz, Ts)}};
}

}  // namespace

const TargetSpec& target_spec(const std::string& name) {
  for (const TargetSpec& t : kTargets) {
    if (t.name == name) return t;
  }
  throw ConfigError("--target", "'" + name + "' is not a target (cortex-m4f, cortex-m7)");
}

TargetRunSummary run_on_target(const TargetSpec& target, const TargetRunOptions& options) {
  const std::vector<ProblemInstance> instances = load_instances(options.results, options.limit);
  const fs::path dir = options.results / "embedded" / (target.name + "_files");
  fs::create_directories(dir);
  write_instances(dir / "instances.bin", instances);
  fs::remove(dir / "answers.bin");
  std::cerr << "hstbench: " << instances.size() << " instances on " << target.name << " ("
            << target.machine << ") under QEMU\n";
  run_harness(target, options, dir);
  const Answers answers = read_answers(dir / "answers.bin", instances.size() * kConfigurations * 2);
  const double per_tick = instructions_per_tick(answers.header);
  if (answers.header.sbrk_after_setup != 0.0) {
    throw std::runtime_error("the heap grew after the set-up");  // the harness fails first
  }
  std::vector<Ocp> problems;  // one for the eight answers of each instance
  for (const ProblemInstance& instance : instances) problems.emplace_back(instance.definition);
  std::vector<Checked> checked;
  for (const AnswerRecord& a : answers.records) {
    const auto i = static_cast<std::size_t>(a.instance);
    checked.push_back(check_answer(problems[i], instances[i], a, per_tick));
  }
  TargetRunSummary summary;
  summary.csv = options.results / "embedded" / (target.name + ".csv");
  summary.json = options.results / "embedded" / (target.name + ".json");
  write_csv(summary.csv, instances, checked);
  const double Ts = instances.front().definition.sampling_time_s;
  std::ofstream json(summary.json);
  json << summary_json(target, options, answers, checked, Ts).dump(2) << "\n";
  if (!json) throw std::runtime_error("cannot write " + summary.json.string());
  summary.answers = static_cast<int>(checked.size());
  for (const Checked& c : checked) summary.passed += c.passed;
  return summary;
}

}  // namespace hst::embedded
