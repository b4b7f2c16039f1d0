// Exact gradient and Hessian of one stage cost V(x) (eq. 10, 17, 29-30) with
// respect to the state, from the model derivatives of model_derivatives.hpp.
// V is a weighted sum of squares of four residuals, so the Gauss-Newton
// Hessian (each residual's own curvature left out) is available too.
#pragma once

#include <Eigen/Core>

#include "core/cost.hpp"
#include "core/model_derivatives.hpp"

namespace hst {

// The exact Hessian, or the Gauss-Newton one (first derivatives only).
enum class HessianKind { kExact, kGaussNewton };

inline constexpr EnumNames<HessianKind, 2> kHessianKindNames{
    {{HessianKind::kExact, "exact"}, {HessianKind::kGaussNewton, "gauss_newton"}}};

template <typename T>
struct BasicStageDerivatives {
  T value;
  State<T> gradient;
  Eigen::Matrix<T, 4, 4> hessian;
};

// `m` holds the model derivatives at x (model_derivatives()). With
// kGaussNewton the Hessian is 2 sum_i w_i grad r_i grad r_i^T: positive
// semidefinite, the residuals' second derivatives left out.
template <typename T>
BasicStageDerivatives<T> stage_derivatives(const BasicCostOptions<T>& options, const State<T>& x,
                                           const BasicModelDerivatives<T>& m, RealOf<T> reference,
                                           HessianKind kind = HessianKind::kExact) {
  using Matrix4 = Eigen::Matrix<T, 4, 4>;
  const BasicCostWeights<T>& w = options.weights;
  BasicStageDerivatives<T> s;
  s.gradient.setZero();
  s.hessian.setZero();
  // A term weight * r^2 adds 2 weight (r grad r) and 2 weight (grad r grad r^T + r hess r).
  const auto add_square = [&](T weight, T r, const State<T>& grad, const Matrix4& hess) {
    const T twice = T(2) * weight;
    s.gradient += twice * r * grad;
    s.hessian += twice * grad * grad.transpose();
    if (kind == HessianKind::kExact) s.hessian += twice * r * hess;
    return weight * r * r;
  };
  State<T> grad = State<T>::Zero();
  Matrix4 hess = Matrix4::Zero();
  T tracked = x[kOmegaM];
  if (options.objective == Objective::kVelocity) {
    grad[kOmegaM] = T(-1);
  } else {
    tracked = m.torque.value;
    grad[kAlphaM] = -m.torque.d_alpha_M;
    grad[kPressure] = -m.torque.d_dp;
    hess(kAlphaM, kAlphaM) = -m.torque.d_alpha_M_alpha_M;
    hess(kAlphaM, kPressure) = hess(kPressure, kAlphaM) = -m.torque.d_alpha_M_dp;
  }
  s.value = add_square(w.w1, reference - tracked, grad, hess);
  const T scale = options.pressure_scale();
  grad.setZero();
  hess.setZero();
  T pressure = x[kPressure];
  if (options.pressure_term == PressureTerm::kRate) {
    pressure = m.pressure_rate;
    grad << m.rate_d_alpha_M, m.rate_d_alpha_P, T(0), m.rate_d_omega;
    hess(kAlphaM, kAlphaM) = m.rate_d_alpha_M_alpha_M;
    hess(kAlphaP, kAlphaP) = m.rate_d_alpha_P_alpha_P;
    hess(kAlphaM, kOmegaM) = hess(kOmegaM, kAlphaM) = m.rate_d_alpha_M_omega;
  } else {
    grad[kPressure] = T(1);
  }
  s.value += add_square(w.w2, scale * pressure, scale * grad, scale * hess);
  const Matrix4 none = Matrix4::Zero();
  s.value += add_square(w.w3, T(1) - x[kAlphaM], -State<T>::Unit(kAlphaM), none);
  s.value += add_square(w.w4, w.p - x[kAlphaP], -State<T>::Unit(kAlphaP), none);
  return s;
}

}  // namespace hst
