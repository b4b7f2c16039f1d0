#include "core/ocp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/second_order_dual.hpp"

namespace hst {
namespace {

constexpr int kStepVariables = 6;  // z = [x_k-1 (4), u_k (2)]
using StepPoint = Eigen::Matrix<double, kStepVariables, 1>;
using StepJacobian = Eigen::Matrix<double, 4, kStepVariables>;
using StepHessian = Eigen::Matrix<double, kStepVariables, kStepVariables>;

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

StepPoint step_point(const State<double>& x, const Eigen::VectorXd& u, int k, int N) {
  StepPoint z;
  z << x, u[k - 1], u[N + k - 1];
  return z;
}

}  // namespace

Ocp::Ocp(OcpDefinition definition)
    : definition_(std::move(definition)), coefficients_(definition_.parameters) {
  const OcpDefinition& d = definition_;
  require(d.horizon >= 1, "horizon N must be at least 1");
  require(d.reference.size() == d.horizon, "reference has " + std::to_string(d.reference.size()) +
                                               " values, horizon N is " +
                                               std::to_string(d.horizon));
  require(std::isfinite(d.sampling_time_s) && d.sampling_time_s > 0.0,
          "sampling time must be positive and finite");
  require(d.x0.allFinite(), "x0 must be finite");
  require(d.reference.allFinite(), "reference must be finite");
  require(std::isfinite(d.exogenous.omega_P) && std::isfinite(d.exogenous.q_U) &&
              std::isfinite(d.exogenous.tau_U),
          "pump speed and disturbances must be finite");
  const int N = d.horizon;
  lower_.resize(2 * N);
  upper_.resize(2 * N);
  lower_.head(N).setConstant(d.parameters.eps_M);
  upper_.head(N).setConstant(1.0);
  lower_.tail(N).setConstant(-1.0);
  upper_.tail(N).setConstant(1.0);
}

std::vector<State<double>> Ocp::predict(const Eigen::VectorXd& u) const {
  const int N = horizon();
  std::vector<State<double>> x(N);
  Point<double> current = point(definition_.x0);
  for (int k = 1; k <= N; ++k) {
    current = step(current, u[k - 1], u[N + k - 1]);
    x[k - 1] = current.x;
  }
  return x;
}

[[gnu::flatten]] double Ocp::cost(const Eigen::VectorXd& u) const {
  const int N = horizon();
  double J = 0.0;
  Point<double> x = point(definition_.x0);
  for (int k = 1; k <= N; ++k) {
    x = step(x, u[k - 1], u[N + k - 1]);
    J += stage_cost(x, k);
  }
  return J;
}

double Ocp::cost_gradient(const Eigen::VectorXd& u, Eigen::VectorXd& gradient) const {
  // Forward: step Jacobians dF/dz and stage gradients dV/dx; backward: the
  // adjoint mu_k = dJ/dx_k = g_k + A_k+1^T mu_k+1, and dJ/du_k = B_k^T mu_k.
  const int N = horizon();
  std::vector<StepJacobian> jacobians(N);
  std::vector<State<double>> stage_gradients(N);
  State<double> x = definition_.x0;
  double J = 0.0;
  for (int k = 1; k <= N; ++k) {
    const auto z = seed_first_order<kStepVariables>(step_point(x, u, k, N));
    const State<Dual1<kStepVariables>> x_dual = z.head<4>();
    const Input<Dual1<kStepVariables>> u_dual = z.tail<2>();
    const State<Dual1<kStepVariables>> next = step(point(x_dual), u_dual).x;
    for (int i = 0; i < 4; ++i) {
      x[i] = next[i].value();
      jacobians[k - 1].row(i) = next[i].derivatives().transpose();
    }
    const auto stage = stage_cost(point(State<Dual1<4>>(seed_first_order<4>(x))), k);
    J += stage.value();
    stage_gradients[k - 1] = stage.derivatives();
  }
  gradient.resize(2 * N);
  State<double> mu = State<double>::Zero();
  for (int k = N; k >= 1; --k) {
    mu = stage_gradients[k - 1] + mu;
    const StepJacobian& jac = jacobians[k - 1];
    gradient[k - 1] = jac.col(4).dot(mu);
    gradient[N + k - 1] = jac.col(5).dot(mu);
    mu = jac.leftCols<4>().transpose() * mu;
  }
  return J;
}

double Ocp::cost_gradient_hessian(const Eigen::VectorXd& u, Eigen::VectorXd& gradient,
                                  Eigen::MatrixXd& hessian) const {
  // With S_k = dx_k/dU, Z_k = dz_k/dU = [S_k-1; E_k] and mu_k the adjoint of
  // x_k, the exact Hessian is
  //   sum_k S_k^T G_k S_k + sum_k Z_k^T (sum_i mu_k,i H_k,i) Z_k,
  // where G_k is the stage Hessian and H_k,i the Hessian of step output i.
  const int N = horizon();
  const int n = 2 * N;
  std::vector<StepJacobian> jacobians(N);
  std::vector<std::array<StepHessian, 4>> step_hessians(N);
  std::vector<State<double>> stage_gradients(N);
  std::vector<Eigen::Matrix4d> stage_hessians(N);
  State<double> x = definition_.x0;
  double J = 0.0;
  for (int k = 1; k <= N; ++k) {
    const auto z = seed_second_order<kStepVariables>(step_point(x, u, k, N));
    const State<Dual2<kStepVariables>> x_dual = z.head<4>();
    const Input<Dual2<kStepVariables>> u_dual = z.tail<2>();
    const State<Dual2<kStepVariables>> next = step(point(x_dual), u_dual).x;
    for (int i = 0; i < 4; ++i) {
      x[i] = next[i].value().value();
      jacobians[k - 1].row(i) = gradient_of(next[i]).transpose();
      step_hessians[k - 1][i] = hessian_of(next[i]);
    }
    const auto stage = stage_cost(point(State<Dual2<4>>(seed_second_order<4>(x))), k);
    J += stage.value().value();
    stage_gradients[k - 1] = gradient_of(stage);
    stage_hessians[k - 1] = hessian_of(stage);
  }

  std::vector<State<double>> adjoints(N);
  State<double> mu = State<double>::Zero();
  for (int k = N; k >= 1; --k) {
    mu = stage_gradients[k - 1] + mu;
    adjoints[k - 1] = mu;
    mu = jacobians[k - 1].leftCols<4>().transpose() * mu;
  }

  gradient.setZero(n);
  hessian.setZero(n, n);
  Eigen::Matrix<double, 4, Eigen::Dynamic> S = Eigen::Matrix<double, 4, Eigen::Dynamic>::Zero(4, n);
  Eigen::Matrix<double, kStepVariables, Eigen::Dynamic> Z(kStepVariables, n);
  for (int k = 1; k <= N; ++k) {
    Z.topRows<4>() = S;
    Z.bottomRows<2>().setZero();
    Z(4, k - 1) = 1.0;
    Z(5, N + k - 1) = 1.0;
    StepHessian weighted = StepHessian::Zero();
    for (int i = 0; i < 4; ++i) weighted += adjoints[k - 1][i] * step_hessians[k - 1][i];
    S = jacobians[k - 1] * Z;
    hessian.noalias() += Z.transpose() * weighted * Z;
    hessian.noalias() += S.transpose() * stage_hessians[k - 1] * S;
    gradient.noalias() += S.transpose() * stage_gradients[k - 1];
  }
  return J;
}

Eigen::VectorXd Ocp::project(const Eigen::VectorXd& u) const {
  return u.cwiseMax(lower_).cwiseMin(upper_);
}

double Ocp::projected_gradient_norm(const Eigen::VectorXd& u,
                                    const Eigen::VectorXd& gradient) const {
  return (project(u - gradient) - u).norm();
}

double Ocp::max_bound_violation(const Eigen::VectorXd& u) const {
  const double below = (lower_ - u).cwiseMax(0.0).maxCoeff();
  const double above = (u - upper_).cwiseMax(0.0).maxCoeff();
  return std::max(below, above);
}

double finite_difference_gradient_hessian(const Ocp& ocp, const Eigen::VectorXd& u, double h,
                                          Eigen::VectorXd& gradient, Eigen::MatrixXd& hessian) {
  const int n = ocp.num_variables();
  const double J0 = ocp.cost(u);
  gradient.resize(n);
  hessian.resize(n, n);
  Eigen::VectorXd v = u;
  const auto cost_at = [&](int i, double di, int j, double dj) {
    v = u;
    v[i] += di;
    v[j] += dj;
    return ocp.cost(v);
  };
  for (int i = 0; i < n; ++i) {
    const double plus = cost_at(i, h, i, 0.0);
    const double minus = cost_at(i, -h, i, 0.0);
    gradient[i] = (plus - minus) / (2.0 * h);
    hessian(i, i) = (plus - 2.0 * J0 + minus) / (h * h);
    for (int j = 0; j < i; ++j) {
      const double pp = cost_at(i, h, j, h);
      const double pm = cost_at(i, h, j, -h);
      const double mp = cost_at(i, -h, j, h);
      const double mm = cost_at(i, -h, j, -h);
      hessian(i, j) = hessian(j, i) = (pp - pm - mp + mm) / (4.0 * h * h);
    }
  }
  return J0;
}

}  // namespace hst
