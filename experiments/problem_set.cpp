#include "experiments/problem_set.hpp"

#include <cmath>
#include <random>

#include "experiments/best_known.hpp"
#include "experiments/closed_loop.hpp"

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

void find_best_known_costs(std::vector<ProblemInstance>& instances, const std::atomic<bool>* stop) {
  BestKnownSearch search;
  for (ProblemInstance& p : instances) {
    if (stop && stop->load()) return;
    const BestKnown best = search.find(Ocp(p.definition), p.warm_start);
    p.best_known_cost = best.result ? best.result->cost : std::numeric_limits<double>::infinity();
    p.best_known_by = best.by;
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
