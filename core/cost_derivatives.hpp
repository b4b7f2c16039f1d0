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

struct StageDerivatives {
  double value;
  State<double> gradient;
  Eigen::Matrix4d hessian;
};

// `m` holds the model derivatives at x (model_derivatives()). With
// kGaussNewton the Hessian is 2 sum_i w_i grad r_i grad r_i^T: positive
// semidefinite, the residuals' second derivatives left out.
inline StageDerivatives stage_derivatives(const CostOptions& options, const State<double>& x,
                                          const ModelDerivatives& m, double reference,
                                          HessianKind kind = HessianKind::kExact) {
  const CostWeights& w = options.weights;
  StageDerivatives s;
  s.gradient.setZero();
  s.hessian.setZero();

  // A term weight * r^2 adds 2 weight (r grad r) and 2 weight (grad r grad r^T + r hess r).
  const auto add_square = [&](double weight, double r, const State<double>& grad,
                              const Eigen::Matrix4d& hess) {
    s.gradient += 2.0 * weight * r * grad;
    s.hessian += 2.0 * weight * grad * grad.transpose();
    if (kind == HessianKind::kExact) s.hessian += 2.0 * weight * r * hess;
    return weight * r * r;
  };

  State<double> grad = State<double>::Zero();
  Eigen::Matrix4d hess = Eigen::Matrix4d::Zero();
  double tracked = x[kOmegaM];
  if (options.objective == Objective::kVelocity) {
    grad[kOmegaM] = -1.0;
  } else {
    tracked = m.torque.value;
    grad[kAlphaM] = -m.torque.d_alpha_M;
    grad[kPressure] = -m.torque.d_dp;
    hess(kAlphaM, kAlphaM) = -m.torque.d_alpha_M_alpha_M;
    hess(kAlphaM, kPressure) = hess(kPressure, kAlphaM) = -m.torque.d_alpha_M_dp;
  }
  s.value = add_square(w.w1, reference - tracked, grad, hess);

  const double scale = options.pressure_unit == PressureUnit::kBar ? 1e-5 : 1.0;
  grad.setZero();
  hess.setZero();
  double pressure = x[kPressure];
  if (options.pressure_term == PressureTerm::kRate) {
    pressure = m.pressure_rate;
    grad << m.rate_d_alpha_M, m.rate_d_alpha_P, 0.0, m.rate_d_omega;
    hess(kAlphaM, kAlphaM) = m.rate_d_alpha_M_alpha_M;
    hess(kAlphaP, kAlphaP) = m.rate_d_alpha_P_alpha_P;
    hess(kAlphaM, kOmegaM) = hess(kOmegaM, kAlphaM) = m.rate_d_alpha_M_omega;
  } else {
    grad[kPressure] = 1.0;
  }
  s.value += add_square(w.w2, scale * pressure, scale * grad, scale * hess);

  const Eigen::Matrix4d none = Eigen::Matrix4d::Zero();
  s.value += add_square(w.w3, 1.0 - x[kAlphaM], -State<double>::Unit(kAlphaM), none);
  s.value += add_square(w.w4, w.p - x[kAlphaP], -State<double>::Unit(kAlphaP), none);
  return s;
}

}  // namespace hst
