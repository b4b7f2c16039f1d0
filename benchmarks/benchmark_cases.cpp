#include "benchmarks/benchmark_cases.hpp"

#include "config/solver_options_file.hpp"
#include "core/shift.hpp"

namespace hst {
namespace {

// One closed-loop step: from x0 (at rest with the inputs `u_held`), the
// reference ramps by `rate` per step; the previous step's optimum, shifted,
// and the state one step along it give the warm-start instance.
Instance make_instance(const std::string& name, Objective objective, const State<double>& x0,
                       double reference_start, double rate, int horizon = 5,
                       bool input_rate = false) {
  OcpDefinition previous;
  previous.cost.objective = objective;
  previous.cost.weights = paper_simulation_weights(objective);
  if (input_rate)
    previous.cost.weights.w_du_M = previous.cost.weights.w_du_P = previous.cost.weights.w1;
  previous.x0 = x0;
  previous.exogenous = {.omega_P = 73.3, .q_U = 1e-12 * x0[kPressure], .tau_U = 7.0};
  previous.horizon = horizon;
  previous.reference.resize(horizon);
  for (int k = 0; k < horizon; ++k) previous.reference[k] = reference_start + rate * (k + 1);
  const auto reference = make_solver("ipopt", YAML::Load("{tolerance: 1e-10}"));
  const Ocp previous_ocp(previous);
  const Eigen::VectorXd previous_u = reference->solve(previous_ocp).u;

  OcpDefinition current = previous;
  current.x0 = previous_ocp.predict(previous_u).front();
  current.reference.array() += rate;
  current.previous_input << previous_u[0], previous_u[horizon];
  Ocp ocp(current);
  const double cost = reference->solve(ocp).cost;
  return {name, std::move(ocp), shifted(previous_u), shifted(previous_u, Shift::kDropLast), cost};
}

}  // namespace

const std::vector<Instance>& instances() {
  static const std::vector<Instance> set = {
      make_instance("velocity_range1", Objective::kVelocity, State<double>(1.0, 0.55, 1.5e6, 40.0),
                    40.0, 0.3),
      make_instance("velocity_transition", Objective::kVelocity,
                    State<double>(1.0, 0.95, 2.0e6, 70.0), 70.0, 0.3),
      make_instance("velocity_range2", Objective::kVelocity, State<double>(0.7, 1.0, 2.7e6, 105.0),
                    105.0, 0.3),
      make_instance("torque", Objective::kTorque, State<double>(1.0, 0.7, 2.2e6, 50.0), 9.3, 0.02),
  };
  return set;
}

const std::vector<Instance>& horizon_instances() {
  static const std::vector<Instance> set = [] {
    std::vector<Instance> out;
    for (int N : {5, 10, 20, 40, 80, 160}) {
      out.push_back(make_instance("velocity_transition_N" + std::to_string(N), Objective::kVelocity,
                                  State<double>(1.0, 0.95, 2.0e6, 70.0), 70.0, 0.3, N));
    }
    for (int N : {5, 40}) {
      out.push_back(make_instance("velocity_transition_rate_N" + std::to_string(N),
                                  Objective::kVelocity, State<double>(1.0, 0.95, 2.0e6, 70.0), 70.0,
                                  0.3, N, true));
    }
    return out;
  }();
  return set;
}

const std::vector<SolverConfig> kConfigs = {
    {"coordinate_newton_10", "coordinate_newton", "{sweeps: 10, initial_guess: warm_start}"},
    {"projected_newton", "projected_newton", "{}"},  // its default: the Gauss-Newton Hessian
    {"projected_newton_exact", "projected_newton", "{hessian: exact}"},
    {"ipopt", "ipopt", "{}"},
    {"ceres_lm", "ceres", "{}"},
    {"ceres_dogleg", "ceres", "{trust_region_strategy: dogleg}"},
    {"nlopt_slsqp", "nlopt", "{algorithm: LD_SLSQP}"},
    {"nlopt_lbfgs", "nlopt", "{algorithm: LD_LBFGS}"},
    {"nlopt_bobyqa", "nlopt", "{algorithm: LN_BOBYQA}"},
};

const std::vector<SolverConfig> kHorizonConfigs = {
    {"projected_newton", "projected_newton", "{}"},
    {"projected_newton_dense", "projected_newton", "{step: dense}"},
    {"projected_newton_riccati", "projected_newton", "{step: riccati}"},
    {"projected_newton_exact", "projected_newton", "{hessian: exact}"},
};

}  // namespace hst
