// Which Hessian the model uses, and when hybrid switches to the exact one.
//
// Which Hessian the minimiser's model uses (options.hpp): Gauss-Newton, the
// exact one, or hybrid's switch from the first to the second once its
// steps near the optimum show linear convergence (docs/solvers.md, "The
// worst case").
#pragma once

#include <limits>

#include "core/ocp.hpp"
#include "solvers/projected_newton/options.hpp"

namespace hst::projected_newton {

template <typename T>
class HessianSchedule {
 public:
  // Near the optimum (the model predicts a decrease below kNearOptimum |J|),
  // a step to the model's minimiser longer than kSlowContraction of the one
  // before is linear convergence.
  static constexpr T kSlowContraction = T(0.5);
  static constexpr T kNearOptimum = T(1e-3);

  explicit HessianSchedule(NewtonHessian option) : option_(option) {}

  // Hybrid starts with Gauss-Newton where J is a sum of squares.
  void start(const BasicOcp<T>& ocp) {
    previous_local_step_ = std::numeric_limits<T>::infinity();
    if (option_ == NewtonHessian::kExact) {
      kind_ = HessianKind::kExact;
    } else if (option_ == NewtonHessian::kGaussNewton || ocp.is_sum_of_squares()) {
      kind_ = HessianKind::kGaussNewton;
    } else {
      kind_ = HessianKind::kExact;
    }
  }

  HessianKind kind() const { return kind_; }

  // Hybrid, while on Gauss-Newton, watches the steps.
  bool watching() const {
    return option_ == NewtonHessian::kHybrid && kind_ == HessianKind::kGaussNewton;
  }

  // After an accepted step of `step_size`, `local` when it went to the
  // model's minimiser, unregularised, near the optimum and changing no
  // bound: the exact Hessian from the accepted point on once two local
  // steps in a row contract by less than kSlowContraction. True when it
  // switched.
  bool switch_if_slow(bool local, T step_size) {
    if (!watching()) return false;
    const bool slow = local && step_size > kSlowContraction * previous_local_step_;
    previous_local_step_ = local ? step_size : std::numeric_limits<T>::infinity();
    if (slow) kind_ = HessianKind::kExact;
    return slow;
  }

 private:
  NewtonHessian option_;
  HessianKind kind_ = HessianKind::kGaussNewton;
  T previous_local_step_ = std::numeric_limits<T>::infinity();
};

}  // namespace hst::projected_newton
