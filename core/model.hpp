// The HST model, written once for any scalar type (double, or an automatic
// differentiation scalar): the four-state dynamics of eq. 9 / eq. 11, the
// extended six-state dynamics of eq. 24 used by the estimator, and the
// hydraulic torque of eq. 30.
//
// State x = [alpha_M, alpha_P, dp, omega_M] (normalised angles, Pa, rad/s),
// input u = [u_M, u_P].
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "core/parameters.hpp"

namespace hst {

template <typename Scalar>
using State = Eigen::Matrix<Scalar, 4, 1>;
template <typename Scalar>
using Input = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar>
using ExtendedState = Eigen::Matrix<Scalar, 6, 1>;

enum StateIndex { kAlphaM = 0, kAlphaP = 1, kPressure = 2, kOmegaM = 3 };
enum ExtendedIndex { kLeakage = 4, kTorqueDisturbance = 5 };
enum InputIndex { kUM = 0, kUP = 1 };

// Signals that the prediction holds constant over the horizon (eq. 20):
// pump speed, leakage flow q_U and disturbance torque tau_U.
struct Exogenous {
  double omega_P = 0.0;  // rad/s
  double q_U = 0.0;      // m^3/s
  double tau_U = 0.0;    // N m
};

// Row 3 of eq. 9: d(dp)/dt. It depends on the state only, which is why the
// cost's pressure-rate term (eq. 17, 29) is a function of x_k alone.
template <typename Scalar, typename Disturbance>
Scalar pressure_rate(const HstParameters& p, const State<Scalar>& x, double omega_P,
                     const Disturbance& q_U) {
  using std::sin;
  using std::tan;
  return (2.0 * p.V_P * omega_P) / p.C_H * tan(p.alpha_P_max * x[kAlphaP]) -
         (2.0 * p.V_M) / p.C_H * sin(p.alpha_M_max * x[kAlphaM]) * x[kOmegaM] - q_U / p.C_H;
}

// Eq. 30: hydraulic motor torque.
template <typename Scalar>
Scalar hydraulic_torque(const HstParameters& p, const State<Scalar>& x) {
  using std::sin;
  return p.V_M * sin(p.alpha_M_max * x[kAlphaM]) * x[kPressure];
}

// Eq. 9 with the disturbances q_U, tau_U of scalar type D (double, or the
// estimator's state scalar).
template <typename Scalar, typename InputScalar, typename D>
State<Scalar> dynamics(const HstParameters& p, const State<Scalar>& x, const Input<InputScalar>& u,
                       double omega_P, const D& q_U, const D& tau_U) {
  State<Scalar> dx;
  dx[kAlphaM] = (p.k_M * u[kUM] - x[kAlphaM]) / p.T_uM;
  dx[kAlphaP] = (p.k_P * u[kUP] - x[kAlphaP]) / p.T_uP;
  dx[kPressure] = pressure_rate(p, x, omega_P, q_U);
  dx[kOmegaM] = (hydraulic_torque(p, x) - p.d_V * x[kOmegaM] - tau_U) / p.J_V;
  return dx;
}

template <typename Scalar, typename InputScalar>
State<Scalar> dynamics(const HstParameters& p, const State<Scalar>& x, const Input<InputScalar>& u,
                       const Exogenous& e) {
  return dynamics(p, x, u, e.omega_P, e.q_U, e.tau_U);
}

// Eq. 24: the state extended by q_U and tau_U, both modelled as integrators
// driven by noise (eq. 20), so their derivatives are zero.
template <typename Scalar>
ExtendedState<Scalar> extended_dynamics(const HstParameters& p, const ExtendedState<Scalar>& xe,
                                        const Input<double>& u, double omega_P) {
  const State<Scalar> x = xe.template head<4>();
  ExtendedState<Scalar> dxe;
  dxe.template head<4>() = dynamics(p, x, u, omega_P, xe[kLeakage], xe[kTorqueDisturbance]);
  dxe[kLeakage] = Scalar(0);
  dxe[kTorqueDisturbance] = Scalar(0);
  return dxe;
}

}  // namespace hst
