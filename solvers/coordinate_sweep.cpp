#include "solvers/coordinate_sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hst {

template <typename T>
CoordinateSweep<T>::CoordinateSweep(int horizon, DerivativeSource derivatives, T perturbation)
    : derivatives_(derivatives),
      perturbation_(perturbation),
      N_(horizon),
      u_(2 * horizon),
      x_(N_ + 1),
      prefix_cost_(N_ + 1),
      workspace_(exact_size()),
      gradient_(2 * exact_size()),
      hessian_(2 * exact_size(), 2 * exact_size()) {}

template <typename T>
void CoordinateSweep<T>::start(const BasicOcp<T>& ocp, const Eigen::VectorXd& initial) {
  if (ocp.horizon() != N_ || initial.size() != u_.size()) {
    throw std::invalid_argument("the sweep is for horizon " + std::to_string(N_));
  }
  ocp_ = &ocp;
  u_ = initial.cast<T>();
  counts_ = {};
  stopped_ = false;
  x_[0] = ocp.point(ocp.x0());
  prefix_cost_[0] = 0;
  recompute_from(1);
}

template <typename T>
void CoordinateSweep<T>::recompute_from(int k) {
  for (int i = k; i <= N_; ++i) {
    x_[i] = ocp_->step(x_[i - 1], u_[i - 1], u_[N_ + i - 1]);
    prefix_cost_[i] = prefix_cost_[i - 1] + ocp_->stage_cost(x_[i], i);
  }
  if (ocp_->has_input_rate()) input_rate_cost_ = ocp_->input_rate_cost(u_);
  ++counts_.cost_evaluations;
}

template <typename T>
T CoordinateSweep<T>::input_rate_terms_of(int j, T value) const {
  const int k = step_of(j);
  const int a = j < N_ ? 0 : 1;
  const T before = k == 1 ? ocp_->previous_input()[a] : u_[j - 1];
  T terms = (value - before) * (value - before);
  if (k < N_) terms += (u_[j + 1] - value) * (u_[j + 1] - value);
  return ocp_->input_rate_weight(a) * terms;
}

template <typename T>
T CoordinateSweep<T>::input_rate_cost_with(int j, T value) const {
  if (!ocp_->has_input_rate()) return 0;
  return input_rate_cost_ - input_rate_terms_of(j, u_[j]) + input_rate_terms_of(j, value);
}

template <typename T>
std::array<T, 2> CoordinateSweep<T>::costs_with(int j, T first, T second) const {
  // The two trajectories are advanced side by side: they are independent, so
  // the processor overlaps their sin/tan evaluations, which dominate a step.
  const int k = step_of(j);
  const bool motor = j < N_;
  const auto input = [&](T value) {
    return motor ? Input<T>(value, u_[N_ + k - 1]) : Input<T>(u_[k - 1], value);
  };
  auto a = ocp_->step(x_[k - 1], input(first));
  auto b = ocp_->step(x_[k - 1], input(second));
  T J_a = prefix_cost_[k - 1] + ocp_->stage_cost(a, k);
  T J_b = prefix_cost_[k - 1] + ocp_->stage_cost(b, k);
  for (int i = k + 1; i <= N_; ++i) {
    const Input<T> u(u_[i - 1], u_[N_ + i - 1]);
    a = ocp_->step(a, u);
    b = ocp_->step(b, u);
    J_a += ocp_->stage_cost(a, i);
    J_b += ocp_->stage_cost(b, i);
  }
  return {J_a + input_rate_cost_with(j, first), J_b + input_rate_cost_with(j, second)};
}

template <typename T>
T CoordinateSweep<T>::run(const std::function<bool()>& stop) {
  const Vector& lower = ocp_->lower_bounds();
  const Vector& upper = ocp_->upper_bounds();
  const T du = perturbation_;
  T largest_move = 0;
  for (int j = 0; j < 2 * N_; ++j) {
    if (stop && j > 0 && j % kCoordinatesBetweenStopChecks == 0 && stop()) {
      stopped_ = true;
      break;
    }
    const T J0 = cost();
    T g = 0;
    T h = 0;
    if (derivatives_ == DerivativeSource::kCentralDifference) {
      const auto [J_plus, J_minus] = costs_with(j, u_[j] + du, u_[j] - du);
      counts_.cost_evaluations += 2;
      g = (J_plus - J_minus) / (T(2) * du);            // eq. 15
      h = (J_plus - T(2) * J0 + J_minus) / (du * du);  // eq. 15
    } else {
      ocp_->cost_gradient_hessian(u_, gradient_, hessian_, workspace_);
      ++counts_.gradient_evaluations;
      ++counts_.hessian_evaluations;
      g = gradient_[j];
      h = hessian_(j, j);
    }

    T next = u_[j];
    if (!std::isfinite(g) || !std::isfinite(h)) {
      ++counts_.safeguarded_steps;
    } else if (h > 0) {
      next = u_[j] - g / h;  // eq. 16, projected below
    } else {
      ++counts_.safeguarded_steps;
      if (g != 0) {
        const T bound = g > 0 ? lower[j] : upper[j];
        ++counts_.cost_evaluations;
        if (costs_with(j, bound, bound)[0] < J0) next = bound;
      }
    }
    // Also brings the paper's zero start for u_M onto its bound.
    next = std::clamp(next, lower[j], upper[j]);
    if (next != u_[j]) {
      largest_move = std::max(largest_move, std::abs(next - u_[j]));
      u_[j] = next;
      recompute_from(step_of(j));
    }
  }
  return largest_move;
}

template class CoordinateSweep<double>;
template class CoordinateSweep<float>;

}  // namespace hst
