// Micro-benchmarks of the OCP and the paper's solver at N = 5, Euler-Heun,
// on a fixed velocity-tracking instance (the range-1 to range-2 transition).
// Success is checked after each timed loop; run with
// --benchmark_out=FILE --benchmark_out_format=json to keep the figures.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "config/scenario_file.hpp"
#include "results/metrics.hpp"
#include "solvers/coordinate_newton.hpp"

namespace hst {
namespace {

Ocp benchmark_ocp() {
  OcpDefinition d;
  d.x0 << 1.0, 0.95, 2.4e6, 70.0;
  d.exogenous = {.omega_P = 73.3, .q_U = 2.4e-6, .tau_U = 7.0};
  d.reference.resize(5);
  d.reference << 71, 72, 73, 74, 75;
  return Ocp(d);
}

Eigen::VectorXd interior_point() {
  Eigen::VectorXd u(10);
  u << 0.95, 0.9, 0.85, 0.8, 0.8, 0.98, 1.0, 1.0, 1.0, 1.0;
  return u;
}

void check(bool ok, benchmark::State& state, const char* what) {
  if (!ok) state.SkipWithError(what);
}

void BM_Cost(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  const Eigen::VectorXd u = interior_point();
  double J = 0.0;
  for (auto _ : state) {
    J = ocp.cost(u);
    benchmark::DoNotOptimize(J);
  }
  check(std::isfinite(J), state, "cost not finite");
}
BENCHMARK(BM_Cost);

void BM_CostGradientHessian(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  const Eigen::VectorXd u = interior_point();
  Eigen::VectorXd g(10);
  Eigen::MatrixXd H(10, 10);
  OcpWorkspace workspace(ocp.horizon());
  double J = 0.0;
  for (auto _ : state) {
    J = ocp.cost_gradient_hessian(u, g, H, workspace);
    benchmark::DoNotOptimize(H.data());
  }
  check(std::isfinite(J) && H.allFinite(), state, "derivatives not finite");
}
BENCHMARK(BM_CostGradientHessian);

void BM_CostGradient(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  const Eigen::VectorXd u = interior_point();
  Eigen::VectorXd g(10);
  OcpWorkspace workspace(ocp.horizon());
  double J = 0.0;
  for (auto _ : state) {
    J = ocp.cost_gradient(u, g, workspace);
    benchmark::DoNotOptimize(g.data());
  }
  check(std::isfinite(J) && g.allFinite(), state, "gradient not finite");
}
BENCHMARK(BM_CostGradient);

// One sweep of the paper's method as written: three full horizon
// simulations per element (J at u_j - du, u_j, u_j + du), 30 at N = 5.
void BM_SweepFullResimulation(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  const Eigen::VectorXd start = interior_point();
  const double du = 1e-4;
  Eigen::VectorXd u = start;
  for (auto _ : state) {
    u = start;
    for (int j = 0; j < u.size(); ++j) {
      const double J0 = ocp.cost(u);
      u[j] += du;
      const double J_plus = ocp.cost(u);
      u[j] -= 2.0 * du;
      const double J_minus = ocp.cost(u);
      u[j] += du;
      const double g = (J_plus - J_minus) / (2.0 * du);
      const double h = (J_plus - 2.0 * J0 + J_minus) / (du * du);
      if (h > 0.0) {
        u[j] = std::clamp(u[j] - g / h, ocp.lower_bounds()[j], ocp.upper_bounds()[j]);
      }
    }
    benchmark::DoNotOptimize(u.data());
  }
  check(ocp.cost(u) < ocp.cost(start), state, "sweep did not lower J");
}
BENCHMARK(BM_SweepFullResimulation);

// The same sweep as coordinate_newton runs it (partial re-simulation),
// sweep after sweep on one iterate, as in a solve.
void BM_CoordinateSweep(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  const Eigen::VectorXd start = interior_point();
  CoordinateSweep<double> sweep(ocp.horizon(), DerivativeSource::kCentralDifference, 1e-4);
  sweep.start(ocp, start);
  for (auto _ : state) {
    benchmark::DoNotOptimize(sweep.run());
  }
  check(ocp.cost(sweep.u()) < ocp.cost(start), state, "sweeps did not lower J");
  state.counters["cost_evaluations_per_sweep"] =
      static_cast<double>(sweep.counts().cost_evaluations) /
      static_cast<double>(state.iterations());
}
BENCHMARK(BM_CoordinateSweep);

// The whole solve (10 sweeps, set-up and the framework's checks included),
// warm-started from a previous solution.
void BM_CoordinateNewtonSolve(benchmark::State& state) {
  const Ocp ocp = benchmark_ocp();
  CoordinateNewton solver(
      {.sweeps = static_cast<int>(state.range(0)), .initial_guess = InitialGuess::kWarmStart});
  const std::optional<Eigen::VectorXd> warm = interior_point();
  SolveResult result;
  for (auto _ : state) {
    result = solver.solve(ocp, warm);
    benchmark::DoNotOptimize(result.u.data());
  }
  check(is_success(result.status), state, "solve failed");
  state.counters["cost"] = result.cost;
  state.counters["cost_evaluations"] = result.cost_evaluations;
}
BENCHMARK(BM_CoordinateNewtonSolve)->Arg(10);

// Issue 4's budget: 60 s of the velocity loop (1200 steps) with the paper's
// solver (10 sweeps), the CVODE plant and the UKF; counters split the time.
void BM_ClosedLoop60s(benchmark::State& state) {
  const Scenario scenario =
      load_scenario_file(std::string(HST_SOURCE_DIR) + "/configs/scenarios/velocity_constant.yaml");
  Controller controller;
  const CoordinateNewtonOptions options{.sweeps = 10, .initial_guess = InitialGuess::kWarmStart};
  controller.name = "coordinate_newton";
  controller.solver = options;
  CoordinateNewton solver(options);
  ClosedLoopResult result;
  for (auto _ : state) {
    result = run_closed_loop(scenario, controller, 1, solver);
    benchmark::DoNotOptimize(result.steps.data());
  }
  check(result.status == RunStatus::kOk && result.steps.size() == 1200, state,
        "run did not finish");
  double solver_s = 0.0, plant_s = 0.0, estimator_s = 0.0;
  for (const StepRecord& r : result.steps) {
    solver_s += r.solve_time_s;
    plant_s += r.plant_time_s;
    estimator_s += r.estimator_time_s;
  }
  state.counters["solver_s"] = solver_s;
  state.counters["plant_s"] = plant_s;
  state.counters["estimator_s"] = estimator_s;
  state.counters["rms_error_settled"] = summarise(result, scenario, controller).rms_error_settled;
}
BENCHMARK(BM_ClosedLoop60s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hst

BENCHMARK_MAIN();
