// Every solver on fixed OCP instances at N = 5 (Euler-Heun), cold (from the
// projected zero input) and warm (the previous step's solution shifted, the
// state advanced one step along it, as in a closed loop): `warm` with the
// textbook shift, `warm_drop_last` with the closed loop's other option
// (core/shift.hpp). Time is the framework's solve_time_s (around the whole
// solve, without its re-evaluation of J and g afterwards). Counters: cost,
// relative gap to an Ipopt reference at tol 1e-10, iterations, evaluations,
// projected-gradient norm. After the run, each solver's median time over
// projected_newton's (its default Gauss-Newton Hessian), from the same run, is printed per
// instance and start. `horizon/...` solves the transition instance at
// N = 5 to 160 with projected_newton: both Hessians, both steps;
// `..._rate_N...` the same with the input-rate term on (w_du_M = w_du_P =
// w1, u_0 the previous step's first input), whose time over the one without
// is printed too.
//
//   hst_solver_benchmarks --benchmark_repetitions=5
//       --benchmark_out=solvers.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <iomanip>
#include <iostream>
#include <map>

#include "benchmarks/benchmark_cases.hpp"
#include "config/solver_options_file.hpp"

namespace hst {
namespace {

enum class Start { kCold, kWarm, kWarmDropLast };
constexpr std::pair<Start, const char*> kStarts[] = {
    {Start::kCold, "cold"}, {Start::kWarm, "warm"}, {Start::kWarmDropLast, "warm_drop_last"}};

void solve(benchmark::State& state, const SolverConfig& config, const Instance& instance,
           Start from) {
  const auto solver = make_solver(config.solver, YAML::Load(config.options));
  std::optional<Eigen::VectorXd> start;
  if (from == Start::kWarm) start = instance.warm_start;
  if (from == Start::kWarmDropLast) start = instance.warm_start_drop_last;
  SolveResult result;
  for (auto _ : state) {
    result = solver->solve(instance.ocp, start);
    benchmark::DoNotOptimize(result.u.data());
    state.SetIterationTime(result.solve_time_s);
  }
  if (result.u.size() != instance.ocp.num_variables() || result.max_bound_violation > 1e-12) {
    state.SkipWithError("no feasible point returned");
  }
  state.counters["cost"] = result.cost;
  state.counters["gap"] = (result.cost - instance.reference_cost) / instance.reference_cost;
  state.counters["iterations"] = result.iterations;
  state.counters["cost_evals"] = result.cost_evaluations;
  state.counters["grad_evals"] = result.gradient_evaluations;
  state.counters["hess_evals"] = result.hessian_evaluations;
  state.counters["pg_norm"] = result.projected_gradient_norm;
  state.counters["success"] = is_success(result.status);
}

// Prints the console report and keeps the medians for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  static constexpr const char* kBaseline = "projected_newton";

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.aggregate_name == "median") medians_[run.run_name.str()] = run.GetAdjustedRealTime();
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (medians_.empty()) return;
    std::cout << "\nsolver median time / projected_newton median time (same run):\n";
    for (const auto& [name, time] : medians_) {
      const auto slash = name.find('/');
      const std::string case_name = name.substr(slash + 1);
      const auto baseline = medians_.find(std::string(kBaseline) + "/" + case_name);
      if (baseline == medians_.end() || name.substr(0, slash) == kBaseline) continue;
      print_ratio(name, time / baseline->second);
    }
    std::cout << "\nmedian time at N / median time at N = 5 (same run):\n";
    for (const auto& [name, time] : medians_) {
      const auto at = name.find("_N");
      if (name.rfind("horizon/", 0) != 0 || at == std::string::npos) continue;
      const auto n5 = medians_.find(name.substr(0, at) + "_N5" + name.substr(name.find('/', at)));
      if (n5 != medians_.end()) print_ratio(name, time / n5->second);
    }
    std::cout << "\nmedian time with the input-rate term / without (same run):\n";
    for (const auto& [name, time] : medians_) {
      const auto at = name.find("_rate_N");
      if (at == std::string::npos) continue;
      const auto without = medians_.find(name.substr(0, at) + name.substr(at + 5));
      if (without != medians_.end()) print_ratio(name, time / without->second);
    }
  }

 private:
  static void print_ratio(const std::string& name, double ratio) {
    std::cout << "  " << std::left << std::setw(60) << name << std::right << std::setw(9)
              << std::fixed << std::setprecision(2) << ratio << "\n";
  }

  std::map<std::string, double> medians_;
};

}  // namespace
}  // namespace hst

namespace {

void register_solve(const std::string& name, const hst::SolverConfig& config,
                    const hst::Instance& instance, hst::Start start) {
  benchmark::RegisterBenchmark(
      name.c_str(),
      [&config, &instance, start](benchmark::State& s) { hst::solve(s, config, instance, start); })
      ->UseManualTime()
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (const hst::SolverConfig& config : hst::kConfigs) {
    for (const hst::Instance& instance : hst::instances()) {
      for (const auto& [start, start_name] : hst::kStarts) {
        register_solve(std::string(config.label) + "/" + instance.name + "/" + start_name, config,
                       instance, start);
      }
    }
  }
  for (const hst::SolverConfig& config : hst::kHorizonConfigs) {
    for (const hst::Instance& instance : hst::horizon_instances()) {
      for (const auto& [start, start_name] : hst::kStarts) {
        if (start == hst::Start::kWarmDropLast) continue;
        register_solve(
            std::string("horizon/") + config.label + "/" + instance.name + "/" + start_name, config,
            instance, start);
      }
    }
  }
  hst::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
