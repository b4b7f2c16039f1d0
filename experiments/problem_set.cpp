#include "experiments/problem_set.hpp"

#include <cmath>
#include <random>

#include "experiments/closed_loop.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/projected_newton.hpp"

namespace hst {
namespace {

// Uniform draws in the ranges the paper's scenarios visit: both operating
// ranges, pressures of a loaded transmission, references near the state.
std::vector<ProblemInstance> random_instances(const RandomProblems& spec) {
  std::mt19937 rng(spec.seed);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<ProblemInstance> instances;
  for (int i = 0; i < spec.count; ++i) {
    ProblemInstance p;
    p.source = "random " + std::to_string(i);
    OcpDefinition& d = p.definition;
    d.cost.objective = spec.objective;
    d.cost.weights = paper_simulation_weights(spec.objective);
    d.horizon = spec.horizon;
    d.discretisation = spec.discretisation;
    const double omega = uniform(20.0, 140.0);
    d.x0 = State<double>(uniform(0.3, 1.0), uniform(0.0, 1.0), uniform(0.5e6, 5e6), omega);
    // The disturbances eq. 28 gives in steady state at this speed (the plant's defaults).
    const PlantDisturbances plant;
    d.exogenous = {73.3, plant.leakage_per_pascal * d.x0[kPressure],
                   plant.friction_torque_Nm * std::tanh(omega / plant.friction_speed_rad_s)};
    const double target =
        spec.objective == Objective::kVelocity ? omega + uniform(-10.0, 10.0) : uniform(8.0, 12.0);
    d.reference = Eigen::VectorXd::Constant(spec.horizon, target);
    instances.push_back(std::move(p));
  }
  return instances;
}

std::optional<std::vector<ProblemInstance>> harvested_instances(const HarvestedProblems& spec,
                                                                const std::atomic<bool>* stop) {
  std::vector<ProblemInstance> instances;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const Scenario& scenario = spec.scenarios[s];
    const Controller& controller = spec.controllers[s];
    ClosedLoopHooks hooks;
    hooks.stop = stop;
    hooks.on_ocp = [&](int k, const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm) {
      if (k == 0 || k % spec.every != 0) return;  // step 0 has no warm start
      instances.push_back(
          {scenario.name + " step " + std::to_string(k), ocp.definition(), warm, 0.0, ""});
    };
    const auto solver = controller.make_solver();
    const ClosedLoopResult result =
        run_closed_loop(scenario, controller, spec.seed, *solver, hooks);
    if (result.status == RunStatus::kCancelled) return std::nullopt;
  }
  return instances;
}

// The lowest verified cost (the framework's check passed, bounds to 1e-12)
// of Ipopt at tol 1e-10 and projected_newton, each from zeros and from the
// warm start, and each from the other's point: the problem is not convex,
// and starts reach different stationary points.
void find_best_known_costs(std::vector<ProblemInstance>& instances, const std::atomic<bool>* stop) {
  IpoptSolver ipopt({.tolerance = 1e-10, .max_iterations = 3000});
  ProjectedNewton newton({});
  for (ProblemInstance& p : instances) {
    if (stop && stop->load()) return;
    const Ocp ocp(p.definition);
    p.best_known_cost = std::numeric_limits<double>::infinity();
    const auto consider = [&](const SolveResult& r, const std::string& how) {
      if (r.status == SolveStatus::kConverged && r.max_bound_violation <= 1e-12 &&
          r.cost < p.best_known_cost) {
        p.best_known_cost = r.cost;
        p.best_known_by = r.solver + " " + how;
      }
      return r;
    };
    const std::string warm = p.warm_start ? "warm" : "cold";
    const SolveResult ipopt_cold = consider(ipopt.solve(ocp), "cold");
    const SolveResult newton_cold = consider(newton.solve(ocp), "cold");
    const SolveResult ipopt_warm = consider(ipopt.solve(ocp, p.warm_start), warm);
    const SolveResult newton_warm = consider(newton.solve(ocp, p.warm_start), warm);
    for (const SolveResult* r : {&ipopt_cold, &ipopt_warm}) {
      if (r->has_usable_point()) consider(newton.solve(ocp, r->u), "from ipopt");
    }
    for (const SolveResult* r : {&newton_cold, &newton_warm}) {
      if (r->has_usable_point()) consider(ipopt.solve(ocp, r->u), "from projected_newton");
    }
  }
}

}  // namespace

std::optional<ProblemSet> build_problem_set(const ProblemSetSpec& spec,
                                            const std::atomic<bool>* stop) {
  ProblemSet set;
  set.name = spec.name;
  if (spec.random) {
    set.instances = random_instances(*spec.random);
  } else {
    auto harvested = harvested_instances(*spec.harvest, stop);
    if (!harvested) return std::nullopt;
    set.instances = std::move(*harvested);
  }
  find_best_known_costs(set.instances, stop);
  if (stop && stop->load()) return std::nullopt;
  return set;
}

}  // namespace hst
