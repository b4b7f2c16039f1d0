// Exact first and second derivatives of eq. 9 and eq. 30 with respect to the
// state, written out by hand for speed (they are checked against automatic
// differentiation of model.hpp in the tests). Rows alpha_M and alpha_P of
// eq. 9 are linear; rows dp and omega_M depend on the state through
// sin(alpha_M,max alpha_M) and tan(alpha_P,max alpha_P) only.
#pragma once

#include <cmath>

#include "core/model.hpp"

namespace hst {

// Derivatives of the hydraulic torque tau_M = V_M sin(c_M alpha_M) dp (eq. 30).
template <typename T>
struct BasicTorqueDerivatives {
  T value;
  T d_alpha_M, d_dp;
  T d_alpha_M_alpha_M, d_alpha_M_dp;
};

// Derivatives of the rows dp (pressure rate) and omega_M of eq. 9.
template <typename T>
struct BasicModelDerivatives {
  T pressure_rate;
  T rate_d_alpha_M, rate_d_alpha_P, rate_d_omega;
  T rate_d_alpha_M_alpha_M, rate_d_alpha_P_alpha_P, rate_d_alpha_M_omega;
  // d(omega_M)/dt = torque / J_V - (d_V / J_V) omega - tau_U / J_V
  BasicTorqueDerivatives<T> torque;
};
using ModelDerivatives = BasicModelDerivatives<double>;

template <typename T>
BasicModelDerivatives<T> model_derivatives(const BasicModelCoefficients<T>& c, const State<T>& x,
                                           const Displacements<T>& d, RealOf<T> omega_P,
                                           RealOf<T> q_U) {
  const T cos_M = std::cos(c.alpha_M_max * x[kAlphaM]);
  const T sec2_P = T(1) + d.tan_P * d.tan_P;
  const T cM = c.alpha_M_max;
  const T cP = c.alpha_P_max;
  const T pump = c.pump_flow * omega_P;
  BasicModelDerivatives<T> m;
  m.pressure_rate = pressure_rate(c, x, d, omega_P, q_U);
  m.rate_d_alpha_M = -c.motor_flow * cM * cos_M * x[kOmegaM];
  m.rate_d_alpha_P = pump * cP * sec2_P;
  m.rate_d_omega = -c.motor_flow * d.sin_M;
  m.rate_d_alpha_M_alpha_M = c.motor_flow * cM * cM * d.sin_M * x[kOmegaM];
  m.rate_d_alpha_P_alpha_P = pump * cP * cP * T(2) * d.tan_P * sec2_P;
  m.rate_d_alpha_M_omega = -c.motor_flow * cM * cos_M;
  m.torque.value = hydraulic_torque(c, x, d);
  m.torque.d_alpha_M = c.V_M * cM * cos_M * x[kPressure];
  m.torque.d_dp = c.V_M * d.sin_M;
  m.torque.d_alpha_M_alpha_M = -c.V_M * cM * cM * d.sin_M * x[kPressure];
  m.torque.d_alpha_M_dp = c.V_M * cM * cos_M;
  return m;
}

}  // namespace hst
