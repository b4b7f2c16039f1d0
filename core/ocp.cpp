#include "core/ocp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/cost_derivatives.hpp"
#include "core/inline.hpp"

namespace hst {
namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

void require_size(Eigen::Index size, int expected, const char* what) {
  if (size == expected) return;  // the message is built only when needed: this is a hot path
  throw std::invalid_argument(std::string(what) + " has size " + std::to_string(size) +
                              ", expected 2N = " + std::to_string(expected));
}

}  // namespace

OcpWorkspace::OcpWorkspace(int horizon)
    : steps_(horizon), sensitivities_(horizon), weighted_(horizon) {}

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
  require(d.previous_input.allFinite(), "previous input must be finite");
  require(std::isfinite(d.cost.weights.w_du_M) && std::isfinite(d.cost.weights.w_du_P),
          "input-rate weights must be finite");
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

void Ocp::require_inputs(ConstVectorRef u) const { require_size(u.size(), 2 * horizon(), "u"); }

std::vector<State<double>> Ocp::predict(ConstVectorRef u) const {
  require_inputs(u);
  std::vector<State<double>> x(horizon());
  along_prediction(u.data(), [&](const Point<double>& at, int k) { x[k - 1] = at.x; });
  return x;
}

HST_FLATTEN double Ocp::cost(ConstVectorRef u) const {
  require_inputs(u);
  double J = 0.0;
  along_prediction(u.data(), [&](const Point<double>& x, int k) { J += stage_cost(x, k); });
  return has_input_rate() ? J + input_rate_cost(u) : J;
}

double Ocp::input_rate_cost(ConstVectorRef u) const {
  require_inputs(u);
  double J = 0.0;
  along_increments(u.data(), [&](int a, int, double increment) {
    J += input_rate_weight(a) * increment * increment;
  });
  return J;
}

// d/du_a,k of w_a (u_a,k - u_a,k-1)^2 is 2 w_a times the increment; u_a,k-1
// gets its negative (none for u_a,0, which is data).
double Ocp::add_input_rate_gradient(ConstVectorRef u, VectorRef gradient) const {
  if (!has_input_rate()) return 0.0;
  const int N = horizon();
  double J = 0.0;
  along_increments(u.data(), [&](int a, int k, double increment) {
    const double w = input_rate_weight(a);
    J += w * increment * increment;
    gradient[a * N + k - 1] += 2.0 * w * increment;
    if (k > 1) gradient[a * N + k - 2] -= 2.0 * w * increment;
  });
  return J;
}

// 2 w_a D^T D with D the first-difference matrix from u_a,0: tridiagonal,
// 4 w_a on the diagonal (2 w_a at the last step), -2 w_a beside it.
void Ocp::add_input_rate_hessian(MatrixRef hessian) const {
  if (!has_input_rate()) return;
  const int N = horizon();
  for (int a = 0; a < 2; ++a) {
    const double w = input_rate_weight(a);
    for (int k = 0; k < N; ++k) {
      const int i = a * N + k;
      hessian(i, i) += k + 1 < N ? 4.0 * w : 2.0 * w;
      if (k + 1 < N) {
        hessian(i, i + 1) -= 2.0 * w;
        hessian(i + 1, i) -= 2.0 * w;
      }
    }
  }
}

template <bool kSecondOrder>
HST_FLATTEN double Ocp::differentiate_steps(ConstVectorRef u, OcpWorkspace& workspace,
                                            HessianKind stage_hessian) const {
  require_inputs(u);
  const int N = horizon();
  if (workspace.horizon() != N) {
    throw std::invalid_argument("workspace is for horizon " + std::to_string(workspace.horizon()) +
                                ", the OCP has " + std::to_string(N));
  }
  const OcpDefinition& d = definition_;
  const Exogenous& e = d.exogenous;
  // Each predicted state's displacements and model derivatives serve twice:
  // for its stage cost and for the first stage of the next step.
  State<double> x = d.x0;
  Displacements<double> at_x = displacements(coefficients_, x);
  ModelDerivatives m = model_derivatives(coefficients_, x, at_x, e.omega_P, e.q_U);
  double J = 0.0;
  for (int k = 1; k <= N; ++k) {
    const Input<double> u_k(u[k - 1], u[N + k - 1]);
    const auto f = [&](const StepJet<kSecondOrder>& s) {
      return dynamics_jet(coefficients_, s, u_k, e);
    };
    const auto k1 = dynamics_jet_at_seed<kSecondOrder>(coefficients_, x, at_x, m, u_k, e);
    const auto next =
        integrate_step(d.discretisation, f, StepJet<kSecondOrder>::seed(x), k1, d.sampling_time_s);
    OcpWorkspace::Step& step = workspace.steps_[k - 1];
    step.jacobian = next.jacobian;
    if constexpr (kSecondOrder) {
      step.hessian_dp = next.hessian_dp;
      step.hessian_omega = next.hessian_omega;
    }
    x = next.value;
    at_x = displacements(coefficients_, x);
    m = model_derivatives(coefficients_, x, at_x, e.omega_P, e.q_U);
    const StageDerivatives stage =
        stage_derivatives(d.cost, x, m, d.reference[k - 1], stage_hessian);
    J += stage.value;
    step.stage_gradient = stage.gradient;
    step.stage_hessian = stage.hessian;
  }
  // Adjoint mu_k = dJ/dx_k = g_k + A_k+1^T mu_k+1, with A = dF/dx.
  State<double> mu = State<double>::Zero();
  for (int k = N; k >= 1; --k) {
    OcpWorkspace::Step& step = workspace.steps_[k - 1];
    mu += step.stage_gradient;
    step.adjoint = mu;
    mu = step.jacobian.leftCols<4>().transpose() * mu;
  }
  return J;
}

double Ocp::cost_gradient(ConstVectorRef u, VectorRef gradient, OcpWorkspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  const double J = differentiate_steps<false>(u, workspace, HessianKind::kExact);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

void Ocp::gradient_from_adjoints(const OcpWorkspace& workspace, VectorRef gradient) const {
  const int N = horizon();
  for (int k = 1; k <= N; ++k) {  // dJ/du_k = B_k^T mu_k
    const OcpWorkspace::Step& step = workspace.steps_[k - 1];
    gradient[k - 1] = step.jacobian.col(4).dot(step.adjoint);
    gradient[N + k - 1] = step.jacobian.col(5).dot(step.adjoint);
  }
}

double Ocp::cost_gradient_hessian(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                                  OcpWorkspace& workspace) const {
  return dense_derivatives(u, gradient, hessian, HessianKind::kExact, workspace);
}

double Ocp::cost_gradient_gauss_newton(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                                       OcpWorkspace& workspace) const {
  return dense_derivatives(u, gradient, hessian, HessianKind::kGaussNewton, workspace);
}

double Ocp::dense_derivatives(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                              HessianKind kind, OcpWorkspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  require_size(hessian.rows(), 2 * horizon(), "hessian rows");
  require_size(hessian.cols(), 2 * horizon(), "hessian columns");
  const double J = differentiate_with_models(u, kind, workspace);
  assemble_hessian(workspace, hessian);
  add_input_rate_hessian(hessian);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

double Ocp::cost_gradient_stage_hessians(ConstVectorRef u, VectorRef gradient, HessianKind kind,
                                         OcpWorkspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  const double J = differentiate_with_models(u, kind, workspace);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

double Ocp::cost_gradient_stage_factors(ConstVectorRef u, VectorRef gradient,
                                        OcpWorkspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  if (!is_sum_of_squares()) {
    throw std::invalid_argument("the Gauss-Newton Hessian needs weights that are not negative");
  }
  const double J = differentiate_steps<false>(u, workspace, HessianKind::kGaussNewton);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

double Ocp::differentiate_with_models(ConstVectorRef u, HessianKind kind,
                                      OcpWorkspace& workspace) const {
  if (kind == HessianKind::kExact) {
    const double J = differentiate_steps<true>(u, workspace, kind);
    compute_stage_models<true>(workspace);
    return J;
  }
  if (!is_sum_of_squares()) {  // tested first: a hot path builds no message
    throw std::invalid_argument("the Gauss-Newton Hessian needs weights that are not negative");
  }
  const double J = differentiate_steps<false>(u, workspace, kind);
  compute_stage_models<false>(workspace);
  return J;
}

bool Ocp::is_sum_of_squares() const {
  const CostWeights& w = definition_.cost.weights;
  return w.w1 >= 0.0 && w.w2 >= 0.0 && w.w3 >= 0.0 && w.w4 >= 0.0 && w.w_du_M >= 0.0 &&
         w.w_du_P >= 0.0;
}

// With S_k = dx_k/dU, Z_k = dz_k/dU = [S_k-1; E_k], G_k the stage Hessian
// and H_k,i the Hessian of step output i, the exact Hessian is
//   sum_k Z_k^T M_k Z_k,  M_k = A_k^T G_k A_k + sum_i mu_k,i H_k,i,  A_k = dF/dz.
// Only the dp and omega outputs have a Hessian (rows alpha are linear).
// Gauss-Newton keeps M_k = A_k^T G_k A_k with G_k's own Gauss-Newton
// Hessian: then the sum is sum_k S_k^T G_k S_k, positive semidefinite.
template <bool kStepCurvature>
void Ocp::compute_stage_models(OcpWorkspace& workspace) const {
  for (OcpWorkspace::Step& step : workspace.steps_) {
    step.model = step.jacobian.transpose() * step.stage_hessian * step.jacobian;
    if constexpr (kStepCurvature) {
      step.model += step.adjoint[kPressure] * step.hessian_dp;
      step.model += step.adjoint[kOmegaM] * step.hessian_omega;
    }
  }
}

// Z_k has one 6 x 2 block per input step i <= k ([S_k-1,i; 0] for i < k,
// [0; I] for i = k), so the sum is built from fixed-size 2 x 2 blocks.
void Ocp::assemble_hessian(OcpWorkspace& workspace, MatrixRef hessian) const {
  const int N = horizon();
  auto& S = workspace.sensitivities_;  // S[i] = d x_k / d u_i+1 (4 x 2)
  auto& W = workspace.weighted_;       // W[i] = M_k Z_k,i (6 x 2)
  hessian.setZero();
  for (int k = 1; k <= N; ++k) {
    const OcpWorkspace::Step& step = workspace.steps_[k - 1];
    const Matrix6& M = step.model;
    for (int i = 0; i < k - 1; ++i) W[i].noalias() = M.leftCols<4>() * S[i];
    W[k - 1] = M.rightCols<2>();
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i <= j; ++i) {
        // Z_k,i^T W_j, with Z_k,i = [S_i; 0] or [0; I].
        const Eigen::Matrix2d block = i < k - 1
                                          ? Eigen::Matrix2d(S[i].transpose() * W[j].topRows<4>())
                                          : Eigen::Matrix2d(W[j].bottomRows<2>());
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b < 2; ++b) hessian(a * N + i, b * N + j) += block(a, b);
        }
      }
    }
    for (int i = 0; i < k - 1; ++i) S[i] = step.jacobian.leftCols<4>() * S[i];
    S[k - 1] = step.jacobian.rightCols<2>();
  }
  // Blocks were added for i <= j only.
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < j; ++i) {
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) hessian(b * N + j, a * N + i) = hessian(a * N + i, b * N + j);
      }
    }
  }
}

double Ocp::cost_gradient(const Eigen::VectorXd& u, Eigen::VectorXd& gradient) const {
  OcpWorkspace workspace(horizon());
  gradient.resize(2 * horizon());
  return cost_gradient(u, gradient, workspace);
}

double Ocp::cost_gradient_hessian(const Eigen::VectorXd& u, Eigen::VectorXd& gradient,
                                  Eigen::MatrixXd& hessian) const {
  return allocating_dense_derivatives(u, gradient, hessian, HessianKind::kExact);
}

double Ocp::cost_gradient_gauss_newton(const Eigen::VectorXd& u, Eigen::VectorXd& gradient,
                                       Eigen::MatrixXd& hessian) const {
  return allocating_dense_derivatives(u, gradient, hessian, HessianKind::kGaussNewton);
}

double Ocp::allocating_dense_derivatives(const Eigen::VectorXd& u, Eigen::VectorXd& gradient,
                                         Eigen::MatrixXd& hessian, HessianKind kind) const {
  OcpWorkspace workspace(horizon());
  gradient.resize(2 * horizon());
  hessian.resize(2 * horizon(), 2 * horizon());
  return dense_derivatives(u, gradient, hessian, kind, workspace);
}

double Ocp::stability_criterion(ConstVectorRef u, double reference_now) const {
  require_inputs(u);
  const Point<double> x0 = point(definition_.x0);
  const double V_0 = hst::stage_cost(definition_.cost, coefficients_, definition_.exogenous, x0.x,
                                     x0.d, reference_now);
  double S = 0.0;
  along_prediction(u.data(), [&](const Point<double>& x, int k) { S += stage_cost(x, k) - V_0; });
  return S;
}

Eigen::VectorXd Ocp::project(ConstVectorRef u) const {
  require_inputs(u);
  return u.cwiseMax(lower_).cwiseMin(upper_);
}

double Ocp::projected_gradient_norm(ConstVectorRef u, ConstVectorRef gradient) const {
  require_inputs(u);
  require_size(gradient.size(), 2 * horizon(), "gradient");
  double sum = 0.0;  // written out: solvers call this in their loops, without allocating
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double step = std::clamp(u[i] - gradient[i], lower_[i], upper_[i]) - u[i];
    sum += step * step;
  }
  return std::sqrt(sum);
}

double Ocp::max_bound_violation(ConstVectorRef u) const {
  require_inputs(u);
  const double below = (lower_ - u).cwiseMax(0.0).maxCoeff();
  const double above = (u - upper_).cwiseMax(0.0).maxCoeff();
  return std::max(below, above);
}

double finite_difference_gradient_hessian(const Ocp& ocp, ConstVectorRef u, double h,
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
