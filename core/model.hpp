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
#include <type_traits>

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
// pump speed, leakage flow q_U and disturbance torque tau_U, in the real
// type T the model is evaluated in (double; float for single precision).
template <typename T>
struct BasicExogenous {
  T omega_P = 0;  // rad/s
  T q_U = 0;      // m^3/s
  T tau_U = 0;    // N m

  template <typename U>
  BasicExogenous<U> cast() const {
    return {U(omega_P), U(q_U), U(tau_U)};
  }
};
using Exogenous = BasicExogenous<double>;

// The parameter groups of eq. 9, formed in double and then rounded to T.
template <typename T>
struct BasicModelCoefficients {
  explicit BasicModelCoefficients(const HstParameters& p)
      : alpha_M_max(T(p.alpha_M_max)),
        alpha_P_max(T(p.alpha_P_max)),
        inv_T_uM(T(1.0 / p.T_uM)),
        gain_uM(T(p.k_M / p.T_uM)),
        inv_T_uP(T(1.0 / p.T_uP)),
        gain_uP(T(p.k_P / p.T_uP)),
        pump_flow(T(2.0 * p.V_P / p.C_H)),
        motor_flow(T(2.0 * p.V_M / p.C_H)),
        inv_C_H(T(1.0 / p.C_H)),
        V_M(T(p.V_M)),
        damping(T(p.d_V / p.J_V)),
        inv_J_V(T(1.0 / p.J_V)) {}

  T alpha_M_max, alpha_P_max;
  T inv_T_uM, gain_uM;  // 1 / T_uM, k_M / T_uM
  T inv_T_uP, gain_uP;  // 1 / T_uP, k_P / T_uP
  T pump_flow;          // 2 V_P / C_H
  T motor_flow;         // 2 V_M / C_H
  T inv_C_H;            // 1 / C_H
  T V_M;                // motor displacement constant
  T damping;            // d_V / J_V
  T inv_J_V;            // 1 / J_V
};
using ModelCoefficients = BasicModelCoefficients<double>;

// A real argument that takes the coefficients' type without deducing it.
template <typename T>
using RealOf = std::type_identity_t<T>;

template <typename Scalar>
struct Displacements {
  Scalar sin_M;  // sin(alpha_M,max alpha_M), eq. 5
  Scalar tan_P;  // tan(alpha_P,max alpha_P), eq. 3
};

template <typename Scalar, typename T>
Displacements<Scalar> displacements(const BasicModelCoefficients<T>& c, const State<Scalar>& x) {
  using std::sin;
  using std::tan;
  return {sin(c.alpha_M_max * x[kAlphaM]), tan(c.alpha_P_max * x[kAlphaP])};
}

// Row 3 of eq. 9: d(dp)/dt. It depends on the state only, which is why the
// cost's pressure-rate term (eq. 17, 29) is a function of x_k alone.
template <typename Scalar, typename T, typename Disturbance>
Scalar pressure_rate(const BasicModelCoefficients<T>& c, const State<Scalar>& x,
                     const Displacements<Scalar>& d, RealOf<T> omega_P, const Disturbance& q_U) {
  return c.pump_flow * omega_P * d.tan_P - c.motor_flow * d.sin_M * x[kOmegaM] - c.inv_C_H * q_U;
}

// Eq. 30: hydraulic motor torque.
template <typename Scalar, typename T>
Scalar hydraulic_torque(const BasicModelCoefficients<T>& c, const State<Scalar>& x,
                        const Displacements<Scalar>& d) {
  return c.V_M * d.sin_M * x[kPressure];
}

// Eq. 9 with the disturbances q_U, tau_U of scalar type D (double, or the
// estimator's state scalar).
template <typename Scalar, typename T, typename InputScalar, typename D>
State<Scalar> dynamics(const BasicModelCoefficients<T>& c, const State<Scalar>& x,
                       const Displacements<Scalar>& d, const Input<InputScalar>& u,
                       RealOf<T> omega_P, const D& q_U, const D& tau_U) {
  State<Scalar> dx;
  dx[kAlphaM] = c.gain_uM * u[kUM] - c.inv_T_uM * x[kAlphaM];
  dx[kAlphaP] = c.gain_uP * u[kUP] - c.inv_T_uP * x[kAlphaP];
  dx[kPressure] = pressure_rate(c, x, d, omega_P, q_U);
  dx[kOmegaM] = c.inv_J_V * (hydraulic_torque(c, x, d) - tau_U) - c.damping * x[kOmegaM];
  return dx;
}

template <typename Scalar, typename T, typename InputScalar, typename D>
State<Scalar> dynamics(const BasicModelCoefficients<T>& c, const State<Scalar>& x,
                       const Input<InputScalar>& u, RealOf<T> omega_P, const D& q_U,
                       const D& tau_U) {
  return dynamics(c, x, displacements(c, x), u, omega_P, q_U, tau_U);
}

template <typename Scalar, typename T, typename InputScalar>
State<Scalar> dynamics(const BasicModelCoefficients<T>& c, const State<Scalar>& x,
                       const Input<InputScalar>& u, const BasicExogenous<T>& e) {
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
