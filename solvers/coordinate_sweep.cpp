#include "solvers/coordinate_sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/inline.hpp"

namespace hst {

CoordinateSweep::CoordinateSweep(const Ocp& ocp, DerivativeSource derivatives, double perturbation,
                                 Eigen::VectorXd& u)
    : ocp_(ocp),
      derivatives_(derivatives),
      perturbation_(perturbation),
      u_(u),
      N_(ocp.horizon()),
      x_(N_ + 1),
      prefix_cost_(N_ + 1),
      workspace_(exact_size()),
      gradient_(2 * exact_size()),
      hessian_(2 * exact_size(), 2 * exact_size()) {
  x_[0] = ocp.point(ocp.definition().x0);
  prefix_cost_[0] = 0.0;
  recompute_from(1);
}

HST_FLATTEN void CoordinateSweep::recompute_from(int k) {
  for (int i = k; i <= N_; ++i) {
    x_[i] = ocp_.step(x_[i - 1], u_[i - 1], u_[N_ + i - 1]);
    prefix_cost_[i] = prefix_cost_[i - 1] + ocp_.stage_cost(x_[i], i);
  }
  if (ocp_.has_input_rate()) input_rate_cost_ = ocp_.input_rate_cost(u_);
  ++counts_.cost_evaluations;
}

double CoordinateSweep::input_rate_terms_of(int j, double value) const {
  const int k = step_of(j);
  const int a = j < N_ ? 0 : 1;
  const double before = k == 1 ? ocp_.definition().previous_input[a] : u_[j - 1];
  double terms = (value - before) * (value - before);
  if (k < N_) terms += (u_[j + 1] - value) * (u_[j + 1] - value);
  return ocp_.input_rate_weight(a) * terms;
}

double CoordinateSweep::input_rate_cost_with(int j, double value) const {
  if (!ocp_.has_input_rate()) return 0.0;
  return input_rate_cost_ - input_rate_terms_of(j, u_[j]) + input_rate_terms_of(j, value);
}

HST_FLATTEN std::array<double, 2> CoordinateSweep::costs_with(int j, double first,
                                                              double second) const {
  // The two trajectories are advanced side by side: they are independent, so
  // the processor overlaps their sin/tan evaluations, which dominate a step.
  const int k = step_of(j);
  const bool motor = j < N_;
  const auto input = [&](double value) {
    return motor ? Input<double>(value, u_[N_ + k - 1]) : Input<double>(u_[k - 1], value);
  };
  Ocp::Point<double> a = ocp_.step(x_[k - 1], input(first));
  Ocp::Point<double> b = ocp_.step(x_[k - 1], input(second));
  double J_a = prefix_cost_[k - 1] + ocp_.stage_cost(a, k);
  double J_b = prefix_cost_[k - 1] + ocp_.stage_cost(b, k);
  for (int i = k + 1; i <= N_; ++i) {
    const Input<double> u(u_[i - 1], u_[N_ + i - 1]);
    a = ocp_.step(a, u);
    b = ocp_.step(b, u);
    J_a += ocp_.stage_cost(a, i);
    J_b += ocp_.stage_cost(b, i);
  }
  return {J_a + input_rate_cost_with(j, first), J_b + input_rate_cost_with(j, second)};
}

double CoordinateSweep::run(const std::function<bool()>& stop) {
  const Eigen::VectorXd& lower = ocp_.lower_bounds();
  const Eigen::VectorXd& upper = ocp_.upper_bounds();
  const double du = perturbation_;
  double largest_move = 0.0;
  for (int j = 0; j < 2 * N_; ++j) {
    if (stop && j > 0 && j % kCoordinatesBetweenStopChecks == 0 && stop()) {
      stopped_ = true;
      break;
    }
    const double J0 = cost();
    double g = 0.0;
    double h = 0.0;
    if (derivatives_ == DerivativeSource::kCentralDifference) {
      const auto [J_plus, J_minus] = costs_with(j, u_[j] + du, u_[j] - du);
      counts_.cost_evaluations += 2;
      g = (J_plus - J_minus) / (2.0 * du);            // eq. 15
      h = (J_plus - 2.0 * J0 + J_minus) / (du * du);  // eq. 15
    } else {
      ocp_.cost_gradient_hessian(u_, gradient_, hessian_, workspace_);
      ++counts_.gradient_evaluations;
      ++counts_.hessian_evaluations;
      g = gradient_[j];
      h = hessian_(j, j);
    }

    double next = u_[j];
    if (!std::isfinite(g) || !std::isfinite(h)) {
      ++counts_.safeguarded_steps;
    } else if (h > 0.0) {
      next = u_[j] - g / h;  // eq. 16, projected below
    } else {
      ++counts_.safeguarded_steps;
      if (g != 0.0) {
        const double bound = g > 0.0 ? lower[j] : upper[j];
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

}  // namespace hst
