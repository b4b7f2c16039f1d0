// The HST model, written once for any scalar type (double, or an automatic
// differentiation scalar): the four-state dynamics of eq. 9 / eq. 11, the
// extended six-state dynamics of eq. 24 used by the estimator, and the
// hydraulic torque of eq. 30.
//
// State x = [alpha_M, alpha_P, dp, omega_M] (normalised angles, Pa, rad/s),
// input u = [u_M, u_P]. The inputs enter eq. 9 linearly; the state enters
// through two displacement factors, sin(alpha_M,max alpha_M) (eq. 5) and
// tan(alpha_P,max alpha_P) (eq. 3). Those are computed once per state
// (`Displacements`), and the parameter groups once per parameter set
// (`ModelCoefficients`), because solvers evaluate eq. 9 millions of times.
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

// The parameter groups of eq. 9.
struct ModelCoefficients {
  explicit ModelCoefficients(const HstParameters& p)
      : alpha_M_max(p.alpha_M_max),
        alpha_P_max(p.alpha_P_max),
        inv_T_uM(1.0 / p.T_uM),
        gain_uM(p.k_M / p.T_uM),
        inv_T_uP(1.0 / p.T_uP),
        gain_uP(p.k_P / p.T_uP),
        pump_flow(2.0 * p.V_P / p.C_H),
        motor_flow(2.0 * p.V_M / p.C_H),
        inv_C_H(1.0 / p.C_H),
        V_M(p.V_M),
        damping(p.d_V / p.J_V),
        inv_J_V(1.0 / p.J_V) {}

  double alpha_M_max, alpha_P_max;
  double inv_T_uM, gain_uM;  // 1 / T_uM, k_M / T_uM
  double inv_T_uP, gain_uP;  // 1 / T_uP, k_P / T_uP
  double pump_flow;          // 2 V_P / C_H
  double motor_flow;         // 2 V_M / C_H
  double inv_C_H;            // 1 / C_H
  double V_M;                // motor displacement constant
  double damping;            // d_V / J_V
  double inv_J_V;            // 1 / J_V
};

template <typename Scalar>
struct Displacements {
  Scalar sin_M;  // sin(alpha_M,max alpha_M), eq. 5
  Scalar tan_P;  // tan(alpha_P,max alpha_P), eq. 3
};

template <typename Scalar>
Displacements<Scalar> displacements(const ModelCoefficients& c, const State<Scalar>& x) {
  using std::sin;
  using std::tan;
  return {sin(c.alpha_M_max * x[kAlphaM]), tan(c.alpha_P_max * x[kAlphaP])};
}

// Row 3 of eq. 9: d(dp)/dt. It depends on the state only, which is why the
// cost's pressure-rate term (eq. 17, 29) is a function of x_k alone.
template <typename Scalar, typename Disturbance>
Scalar pressure_rate(const ModelCoefficients& c, const State<Scalar>& x,
                     const Displacements<Scalar>& d, double omega_P, const Disturbance& q_U) {
  return c.pump_flow * omega_P * d.tan_P - c.motor_flow * d.sin_M * x[kOmegaM] - c.inv_C_H * q_U;
}

// Eq. 30: hydraulic motor torque.
template <typename Scalar>
Scalar hydraulic_torque(const ModelCoefficients& c, const State<Scalar>& x,
                        const Displacements<Scalar>& d) {
  return c.V_M * d.sin_M * x[kPressure];
}

// Eq. 9 with the disturbances q_U, tau_U of scalar type D (double, or the
// estimator's state scalar).
template <typename Scalar, typename InputScalar, typename D>
State<Scalar> dynamics(const ModelCoefficients& c, const State<Scalar>& x,
                       const Displacements<Scalar>& d, const Input<InputScalar>& u, double omega_P,
                       const D& q_U, const D& tau_U) {
  State<Scalar> dx;
  dx[kAlphaM] = c.gain_uM * u[kUM] - c.inv_T_uM * x[kAlphaM];
  dx[kAlphaP] = c.gain_uP * u[kUP] - c.inv_T_uP * x[kAlphaP];
  dx[kPressure] = pressure_rate(c, x, d, omega_P, q_U);
  dx[kOmegaM] = c.inv_J_V * (hydraulic_torque(c, x, d) - tau_U) - c.damping * x[kOmegaM];
  return dx;
}

template <typename Scalar, typename InputScalar, typename D>
State<Scalar> dynamics(const ModelCoefficients& c, const State<Scalar>& x,
                       const Input<InputScalar>& u, double omega_P, const D& q_U, const D& tau_U) {
  return dynamics(c, x, displacements(c, x), u, omega_P, q_U, tau_U);
}

template <typename Scalar, typename InputScalar>
State<Scalar> dynamics(const ModelCoefficients& c, const State<Scalar>& x,
                       const Input<InputScalar>& u, const Exogenous& e) {
  return dynamics(c, x, displacements(c, x), u, e.omega_P, e.q_U, e.tau_U);
}

// Eq. 24: the state extended by q_U and tau_U, both modelled as integrators
// driven by noise (eq. 20), so their derivatives are zero.
template <typename Scalar>
ExtendedState<Scalar> extended_dynamics(const ModelCoefficients& c, const ExtendedState<Scalar>& xe,
                                        const Input<double>& u, double omega_P) {
  const State<Scalar> x = xe.template head<4>();
  ExtendedState<Scalar> dxe;
  dxe.template head<4>() = dynamics(c, x, u, omega_P, xe[kLeakage], xe[kTorqueDisturbance]);
  dxe[kLeakage] = Scalar(0);
  dxe[kTorqueDisturbance] = Scalar(0);
  return dxe;
}

}  // namespace hst
