// Second-order forward propagation through one discretisation step
// F(z), z = [x_k-1 (4), u_k (2)]: a state together with its Jacobian and the
// Hessians of its nonlinear rows with respect to z. The discretisations of
// discretisation.hpp only add and scale states and call f, so the same
// integrate_step() drives this type; f applies the chain rule with the exact
// model derivatives of model_derivatives.hpp.
//
// Rows alpha_M and alpha_P stay linear in z through every stage (eq. 7 is
// linear), so only the dp and omega_M rows carry a Hessian; with
// kSecondOrder false the Hessians are left alone (gradient-only use).
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "core/aliases.hpp"
#include "core/model_derivatives.hpp"

namespace hst {

template <typename T, bool kSecondOrder>
struct StepJet {
  using Scalar = T;  // what integrate_step() scales by

  // Empty when only first derivatives are wanted.
  using Hessian = std::conditional_t<kSecondOrder, Matrix6Of<T>, Eigen::Matrix<T, 0, 0>>;

  State<T> value;
  Matrix46Of<T> jacobian;  // d value / dz
  Hessian hessian_dp;      // d^2 value[dp] / dz^2
  Hessian hessian_omega;   // d^2 value[omega_M] / dz^2

  // z itself: x_k-1 with d x / dz = [I 0].
  static StepJet seed(const State<T>& x) {
    StepJet s;
    s.value = x;
    s.jacobian.setZero();
    s.jacobian.template leftCols<4>().setIdentity();
    if constexpr (kSecondOrder) {
      s.hessian_dp.setZero();
      s.hessian_omega.setZero();
    }
    return s;
  }
};

template <typename T, bool kSecondOrder>
StepJet<T, kSecondOrder> operator+(const StepJet<T, kSecondOrder>& a,
                                   const StepJet<T, kSecondOrder>& b) {
  StepJet<T, kSecondOrder> sum;
  sum.value = a.value + b.value;
  sum.jacobian = a.jacobian + b.jacobian;
  if constexpr (kSecondOrder) {
    sum.hessian_dp = a.hessian_dp + b.hessian_dp;
    sum.hessian_omega = a.hessian_omega + b.hessian_omega;
  }
  return sum;
}

template <typename T, bool kSecondOrder>
StepJet<T, kSecondOrder> operator*(RealOf<T> s, const StepJet<T, kSecondOrder>& a) {
  StepJet<T, kSecondOrder> scaled;
  scaled.value = s * a.value;
  scaled.jacobian = s * a.jacobian;
  if constexpr (kSecondOrder) {
    scaled.hessian_dp = s * a.hessian_dp;
    scaled.hessian_omega = s * a.hessian_omega;
  }
  return scaled;
}

// f(s, u) of eq. 9 with its derivatives by the chain rule; u = z[4..5].
template <typename T, bool kSecondOrder>
StepJet<T, kSecondOrder> dynamics_jet(const BasicModelCoefficients<T>& c,
                                      const StepJet<T, kSecondOrder>& s, const Input<T>& u,
                                      const BasicExogenous<T>& e) {
  using Matrix6 = Matrix6Of<T>;
  const Displacements<T> d = displacements(c, s.value);
  const BasicModelDerivatives<T> m = model_derivatives(c, s.value, d, e.omega_P, e.q_U);
  StepJet<T, kSecondOrder> k;
  k.value = dynamics(c, s.value, d, u, e.omega_P, e.q_U, e.tau_U);

  const auto r_M = s.jacobian.row(kAlphaM);
  const auto r_P = s.jacobian.row(kAlphaP);
  const auto r_dp = s.jacobian.row(kPressure);
  const auto r_w = s.jacobian.row(kOmegaM);
  k.jacobian.row(kAlphaM) = -c.inv_T_uM * r_M;
  k.jacobian(kAlphaM, 4) += c.gain_uM;
  k.jacobian.row(kAlphaP) = -c.inv_T_uP * r_P;
  k.jacobian(kAlphaP, 5) += c.gain_uP;
  k.jacobian.row(kPressure) =
      m.rate_d_alpha_M * r_M + m.rate_d_alpha_P * r_P + m.rate_d_omega * r_w;
  const T w_d_alpha_M = c.inv_J_V * m.torque.d_alpha_M;
  const T w_d_dp = c.inv_J_V * m.torque.d_dp;
  k.jacobian.row(kOmegaM) = w_d_alpha_M * r_M + w_d_dp * r_dp - c.damping * r_w;

  if constexpr (kSecondOrder) {
    // Hessian of row i: s_z^T (d^2 f_i / dx^2) s_z + sum_j (d f_i / dx_j) s_j,zz;
    // only the dp and omega rows of s have a second derivative.
    const Matrix6 MM = r_M.transpose() * r_M;
    const Matrix6 Mw = r_M.transpose() * r_w;
    const Matrix6 Mdp = r_M.transpose() * r_dp;
    k.hessian_dp =
        m.rate_d_alpha_M_alpha_M * MM + m.rate_d_alpha_P_alpha_P * (r_P.transpose() * r_P) +
        m.rate_d_alpha_M_omega * (Mw + Mw.transpose()) + m.rate_d_omega * s.hessian_omega;
    k.hessian_omega = c.inv_J_V * (m.torque.d_alpha_M_alpha_M * MM +
                                   m.torque.d_alpha_M_dp * (Mdp + Mdp.transpose())) +
                      w_d_dp * s.hessian_dp - c.damping * s.hessian_omega;
  }
  return k;
}

// dynamics_jet at the seed z itself (d x/dz = [I 0], no second derivative):
// the chain rule collapses to the model derivatives, without the outer
// products. Every step starts here, so it is worth the special case.
// `d` and `m` are the displacements and model derivatives at x.
template <bool kSecondOrder, typename T>
StepJet<T, kSecondOrder> dynamics_jet_at_seed(const BasicModelCoefficients<T>& c, const State<T>& x,
                                              const Displacements<T>& d,
                                              const BasicModelDerivatives<T>& m, const Input<T>& u,
                                              const BasicExogenous<T>& e) {
  StepJet<T, kSecondOrder> k;
  k.value = dynamics(c, x, d, u, e.omega_P, e.q_U, e.tau_U);
  k.jacobian.setZero();
  k.jacobian(kAlphaM, kAlphaM) = -c.inv_T_uM;
  k.jacobian(kAlphaM, 4) = c.gain_uM;
  k.jacobian(kAlphaP, kAlphaP) = -c.inv_T_uP;
  k.jacobian(kAlphaP, 5) = c.gain_uP;
  k.jacobian(kPressure, kAlphaM) = m.rate_d_alpha_M;
  k.jacobian(kPressure, kAlphaP) = m.rate_d_alpha_P;
  k.jacobian(kPressure, kOmegaM) = m.rate_d_omega;
  k.jacobian(kOmegaM, kAlphaM) = c.inv_J_V * m.torque.d_alpha_M;
  k.jacobian(kOmegaM, kPressure) = c.inv_J_V * m.torque.d_dp;
  k.jacobian(kOmegaM, kOmegaM) = -c.damping;
  if constexpr (kSecondOrder) {
    k.hessian_dp.setZero();
    k.hessian_dp(kAlphaM, kAlphaM) = m.rate_d_alpha_M_alpha_M;
    k.hessian_dp(kAlphaP, kAlphaP) = m.rate_d_alpha_P_alpha_P;
    k.hessian_dp(kAlphaM, kOmegaM) = k.hessian_dp(kOmegaM, kAlphaM) = m.rate_d_alpha_M_omega;
    k.hessian_omega.setZero();
    k.hessian_omega(kAlphaM, kAlphaM) = c.inv_J_V * m.torque.d_alpha_M_alpha_M;
    k.hessian_omega(kAlphaM, kPressure) = k.hessian_omega(kPressure, kAlphaM) =
        c.inv_J_V * m.torque.d_alpha_M_dp;
  }
  return k;
}

}  // namespace hst
