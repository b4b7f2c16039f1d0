// Random but physically sensible OCP instances for the tests: states and
// references inside the operating envelope of rostock_like.
#pragma once

#include <cmath>
#include <random>

#include "core/ocp.hpp"

namespace hst::testing_support {

// A uniform draw in [lo, hi).
inline double between(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// The paper's problem with its simulation weights; state and references unset.
inline OcpDefinition paper_definition(Objective objective, Discretisation discretisation,
                                      int horizon) {
  OcpDefinition d;
  d.cost.objective = objective;
  d.cost.weights = paper_simulation_weights(objective);
  d.horizon = horizon;
  d.discretisation = discretisation;
  d.reference.resize(horizon);
  return d;
}

inline OcpDefinition random_definition(std::mt19937& rng, Objective objective,
                                       Discretisation discretisation, int horizon) {
  const auto between = [&](double lo, double hi) { return testing_support::between(rng, lo, hi); };
  OcpDefinition d = paper_definition(objective, discretisation, horizon);
  d.x0 << between(0.4, 1.0), between(-0.2, 1.0), between(5e5, 6e6), between(10.0, 200.0);
  d.exogenous = {
      .omega_P = between(65.0, 80.0), .q_U = between(0.0, 5e-6), .tau_U = between(0.0, 9.0)};
  const double start =
      objective == Objective::kVelocity ? between(20.0, 200.0) : between(6.0, 13.0);
  const double slope = objective == Objective::kVelocity ? between(-2.0, 2.0) : between(-0.2, 0.2);
  for (int k = 0; k < horizon; ++k) d.reference[k] = start + slope * (k + 1);
  return d;
}

// An instance as the closed loop meets it: x_0 at the steady state of
// random displacement settings with the plant's disturbances (eq. 28:
// q_U = 1e-12 dp, tau_U = 7 N m away from standstill), the controller's
// estimates of q_U and tau_U equal to them, and a reference that moves away
// from the current output by up to about 10 per cent over the horizon.
inline OcpDefinition operating_point_definition(std::mt19937& rng, Objective objective,
                                                Discretisation discretisation, int horizon) {
  const auto between = [&](double lo, double hi) { return testing_support::between(rng, lo, hi); };
  OcpDefinition d = paper_definition(objective, discretisation, horizon);
  const HstParameters& p = d.parameters;
  const double alpha_M = between(0.35, 1.0);
  const double alpha_P = between(0.15, 1.0);
  const double omega_P = between(68.0, 78.0);
  const double sin_M = std::sin(p.alpha_M_max * alpha_M);
  const double tan_P = std::tan(p.alpha_P_max * alpha_P);
  constexpr double kLeakage = 1e-12;  // m^3/(s Pa), eq. 28
  constexpr double kFriction = 7.0;   // N m, eq. 28 for omega >> 0.1 rad/s
  // Steady state of eq. 9: flow balance and torque balance, solved for omega, dp.
  const double omega = (2.0 * p.V_P * tan_P * omega_P - kLeakage * kFriction / (p.V_M * sin_M)) /
                       (2.0 * p.V_M * sin_M + kLeakage * p.d_V / (p.V_M * sin_M));
  const double dp = (p.d_V * omega + kFriction) / (p.V_M * sin_M);
  d.x0 << alpha_M, alpha_P, dp, omega;
  d.exogenous = {.omega_P = omega_P, .q_U = kLeakage * dp, .tau_U = kFriction};
  const double output = objective == Objective::kVelocity ? omega : p.V_M * sin_M * dp;
  const double target = output * between(0.9, 1.1);
  for (int k = 0; k < horizon; ++k) d.reference[k] = output + (target - output) * (k + 1) / horizon;
  return d;
}

inline Eigen::VectorXd random_interior_point(std::mt19937& rng, const Ocp& ocp) {
  Eigen::VectorXd u(ocp.num_variables());
  for (int i = 0; i < u.size(); ++i) {
    u[i] = ocp.lower_bounds()[i] +
           between(rng, 0.05, 0.95) * (ocp.upper_bounds()[i] - ocp.lower_bounds()[i]);
  }
  return u;
}

}  // namespace hst::testing_support
