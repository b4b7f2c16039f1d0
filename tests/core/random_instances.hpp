// Random but physically sensible OCP instances for the tests: states and
// references inside the operating envelope of rostock_like.
#pragma once

#include <random>

#include "core/ocp.hpp"

namespace hst::testing_support {

inline OcpDefinition random_definition(std::mt19937& rng, Objective objective,
                                       Discretisation discretisation, int horizon) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  OcpDefinition d;
  d.cost.objective = objective;
  d.cost.weights = paper_simulation_weights(objective);
  d.horizon = horizon;
  d.discretisation = discretisation;
  d.x0 << between(0.4, 1.0), between(-0.2, 1.0), between(5e5, 6e6), between(10.0, 200.0);
  d.exogenous = {
      .omega_P = between(65.0, 80.0), .q_U = between(0.0, 5e-6), .tau_U = between(0.0, 9.0)};
  d.reference.resize(horizon);
  const double start =
      objective == Objective::kVelocity ? between(20.0, 200.0) : between(6.0, 13.0);
  const double slope = objective == Objective::kVelocity ? between(-2.0, 2.0) : between(-0.2, 0.2);
  for (int k = 0; k < horizon; ++k) d.reference[k] = start + slope * (k + 1);
  return d;
}

inline Eigen::VectorXd random_interior_point(std::mt19937& rng, const Ocp& ocp) {
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  Eigen::VectorXd u(ocp.num_variables());
  for (int i = 0; i < u.size(); ++i) {
    u[i] = ocp.lower_bounds()[i] + unit(rng) * (ocp.upper_bounds()[i] - ocp.lower_bounds()[i]);
  }
  return u;
}

}  // namespace hst::testing_support
