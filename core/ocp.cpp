#include "core/ocp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/cost_derivatives.hpp"
#include "core/inline.hpp"

namespace hst {
namespace {

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

void require_size(Eigen::Index size, int expected, const char* what) {
  if (size == expected) return;  // the message is built only when needed: this is a hot path
  throw std::invalid_argument(std::string(what) + " has size " + std::to_string(size) +
                              ", expected 2N = " + std::to_string(expected));
}

// What changes from one NMPC step to the next, finite.
void require_finite_step(const OcpDefinition& d) {
  require(d.x0.allFinite(), "x0 must be finite");
  require(d.reference.allFinite(), "reference must be finite");
  require(d.previous_input.allFinite(), "previous input must be finite");
  require(std::isfinite(d.exogenous.omega_P) && std::isfinite(d.exogenous.q_U) &&
              std::isfinite(d.exogenous.tau_U),
          "pump speed and disturbances must be finite");
}

}  // namespace

template <typename T>
BasicOcp<T>::BasicOcp(OcpDefinition definition)
    : definition_(std::move(definition)),
      coefficients_(definition_.parameters),
      cost_(definition_.cost.template cast<T>()),
      exogenous_(definition_.exogenous.template cast<T>()),
      x0_(definition_.x0.template cast<T>()),
      reference_(definition_.reference.template cast<T>()),
      previous_input_(definition_.previous_input.template cast<T>()),
      sampling_time_(T(definition_.sampling_time_s)) {
  const OcpDefinition& d = definition_;
  const CostWeights& w = d.cost.weights;
  sum_of_squares_ = w.w1 >= 0.0 && w.w2 >= 0.0 && w.w3 >= 0.0 && w.w4 >= 0.0 && w.w_du_M >= 0.0 &&
                    w.w_du_P >= 0.0;
  require(d.horizon >= 1, "horizon N must be at least 1");
  if (d.reference.size() != d.horizon) {  // the message only when needed: a target builds OCPs
    throw std::invalid_argument("reference has " + std::to_string(d.reference.size()) +
                                " values, horizon N is " + std::to_string(d.horizon));
  }
  require(std::isfinite(d.sampling_time_s) && d.sampling_time_s > 0.0,
          "sampling time must be positive and finite");
  require(std::isfinite(d.cost.weights.w_du_M) && std::isfinite(d.cost.weights.w_du_P),
          "input-rate weights must be finite");
  require_finite_step(d);
  const int N = d.horizon;
  lower_.resize(2 * N);
  upper_.resize(2 * N);
  lower_.head(N).setConstant(T(d.parameters.eps_M));
  upper_.head(N).setConstant(T(1));
  lower_.tail(N).setConstant(T(-1));
  upper_.tail(N).setConstant(T(1));
}

template <typename T>
bool BasicOcp<T>::has_structure_of(const OcpDefinition& next) const {
  const OcpDefinition& d = definition_;
  return next.horizon == d.horizon && next.reference.size() == d.reference.size() &&
         next.sampling_time_s == d.sampling_time_s && next.discretisation == d.discretisation &&
         next.cost == d.cost && next.parameters == d.parameters;
}

template <typename T>
void BasicOcp<T>::update_step(const OcpDefinition& next) {
  if (!has_structure_of(next)) {
    throw std::invalid_argument("update_step: another model, cost, horizon or sampling time");
  }
  require_finite_step(next);
  definition_.x0 = next.x0;
  definition_.exogenous = next.exogenous;
  definition_.reference = next.reference;  // the same size: no allocation
  definition_.previous_input = next.previous_input;
  exogenous_ = next.exogenous.template cast<T>();
  x0_ = next.x0.template cast<T>();
  reference_ = next.reference.template cast<T>();
  previous_input_ = next.previous_input.template cast<T>();
}

template <typename T>
void BasicOcp<T>::require_inputs(ConstVectorRef u) const {
  require_size(u.size(), 2 * horizon(), "u");
}

template <typename T>
std::vector<State<T>> BasicOcp<T>::predict(ConstVectorRef u) const {
  require_inputs(u);
  std::vector<State<T>> x(horizon());
  along_prediction(u.data(), [&](const Point<T>& at, int k) { x[k - 1] = at.x; });
  return x;
}

template <typename T>
T BasicOcp<T>::cost(ConstVectorRef u) const {
  require_inputs(u);
  T J = 0;
  along_prediction(u.data(), [&](const Point<T>& x, int k) { J += stage_cost(x, k); });
  return has_input_rate() ? J + input_rate_cost(u) : J;
}

template <typename T>
T BasicOcp<T>::input_rate_cost(ConstVectorRef u) const {
  require_inputs(u);
  T J = 0;
  along_increments(u.data(), [&](int a, int, T increment) {
    J += input_rate_weight(a) * increment * increment;
  });
  return J;
}

// d/du_a,k of w_a (u_a,k - u_a,k-1)^2 is 2 w_a times the increment; u_a,k-1
// gets its negative (none for u_a,0, which is data).
template <typename T>
T BasicOcp<T>::add_input_rate_gradient(ConstVectorRef u, VectorRef gradient) const {
  if (!has_input_rate()) return 0;
  const int N = horizon();
  T J = 0;
  along_increments(u.data(), [&](int a, int k, T increment) {
    const T w = input_rate_weight(a);
    J += w * increment * increment;
    gradient[a * N + k - 1] += T(2) * w * increment;
    if (k > 1) gradient[a * N + k - 2] -= T(2) * w * increment;
  });
  return J;
}

// 2 w_a D^T D with D the first-difference matrix from u_a,0: tridiagonal,
// 4 w_a on the diagonal (2 w_a at the last step), -2 w_a beside it.
template <typename T>
void BasicOcp<T>::add_input_rate_hessian(MatrixRef hessian) const {
  if (!has_input_rate()) return;
  const int N = horizon();
  for (int a = 0; a < 2; ++a) {
    const T w = input_rate_weight(a);
    for (int k = 0; k < N; ++k) {
      const int i = a * N + k;
      hessian(i, i) += k + 1 < N ? T(4) * w : T(2) * w;
      if (k + 1 < N) {
        hessian(i, i + 1) -= T(2) * w;
        hessian(i + 1, i) -= T(2) * w;
      }
    }
  }
}

template <typename T>
template <bool kSecondOrder>
T BasicOcp<T>::differentiate_steps(ConstVectorRef u, Workspace& workspace,
                                   HessianKind stage_hessian) const {
  require_inputs(u);
  const int N = horizon();
  if (workspace.horizon() != N) {
    throw std::invalid_argument("workspace is for horizon " + std::to_string(workspace.horizon()) +
                                ", the OCP has " + std::to_string(N));
  }
  const BasicExogenous<T>& e = exogenous_;
  using Jet = StepJet<T, kSecondOrder>;
  // Each predicted state's displacements and model derivatives serve twice:
  // for its stage cost and for the first stage of the next step.
  State<T> x = x0_;
  Displacements<T> at_x = displacements(coefficients_, x);
  BasicModelDerivatives<T> m = model_derivatives(coefficients_, x, at_x, e.omega_P, e.q_U);
  T J = 0;
  for (int k = 1; k <= N; ++k) {
    const Input<T> u_k(u[k - 1], u[N + k - 1]);
    const auto f = [&](const Jet& s) { return dynamics_jet(coefficients_, s, u_k, e); };
    const auto k1 = dynamics_jet_at_seed<kSecondOrder>(coefficients_, x, at_x, m, u_k, e);
    const auto next =
        integrate_step(definition_.discretisation, f, Jet::seed(x), k1, sampling_time_);
    typename Workspace::Step& step = workspace.steps_[k - 1];
    step.jacobian = next.jacobian;
    if constexpr (kSecondOrder) {
      step.hessian_dp = next.hessian_dp;
      step.hessian_omega = next.hessian_omega;
    }
    x = next.value;
    at_x = displacements(coefficients_, x);
    m = model_derivatives(coefficients_, x, at_x, e.omega_P, e.q_U);
    const BasicStageDerivatives<T> stage =
        stage_derivatives(cost_, x, m, reference_[k - 1], stage_hessian);
    J += stage.value;
    step.stage_gradient = stage.gradient;
    step.stage_hessian = stage.hessian;
  }
  // Adjoint mu_k = dJ/dx_k = g_k + A_k+1^T mu_k+1, with A = dF/dx.
  State<T> mu = State<T>::Zero();
  for (int k = N; k >= 1; --k) {
    typename Workspace::Step& step = workspace.steps_[k - 1];
    mu += step.stage_gradient;
    step.adjoint = mu;
    mu = step.jacobian.template leftCols<4>().transpose() * mu;
  }
  return J;
}

template <typename T>
T BasicOcp<T>::cost_gradient(ConstVectorRef u, VectorRef gradient, Workspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  const T J = differentiate_steps<false>(u, workspace, HessianKind::kExact);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

template <typename T>
void BasicOcp<T>::gradient_from_adjoints(const Workspace& workspace, VectorRef gradient) const {
  const int N = horizon();
  for (int k = 1; k <= N; ++k) {  // dJ/du_k = B_k^T mu_k
    const typename Workspace::Step& step = workspace.steps_[k - 1];
    gradient[k - 1] = step.jacobian.col(4).dot(step.adjoint);
    gradient[N + k - 1] = step.jacobian.col(5).dot(step.adjoint);
  }
}

template <typename T>
T BasicOcp<T>::cost_gradient_hessian(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                                     Workspace& workspace) const {
  return dense_derivatives(u, gradient, hessian, HessianKind::kExact, workspace);
}

template <typename T>
T BasicOcp<T>::cost_gradient_gauss_newton(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                                          Workspace& workspace) const {
  return dense_derivatives(u, gradient, hessian, HessianKind::kGaussNewton, workspace);
}

template <typename T>
T BasicOcp<T>::dense_derivatives(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                                 HessianKind kind, Workspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  require_size(hessian.rows(), 2 * horizon(), "hessian rows");
  require_size(hessian.cols(), 2 * horizon(), "hessian columns");
  const T J = differentiate_with_models(u, kind, workspace);
  assemble_hessian(workspace, hessian);
  add_input_rate_hessian(hessian);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

template <typename T>
T BasicOcp<T>::cost_gradient_stage_hessians(ConstVectorRef u, VectorRef gradient, HessianKind kind,
                                            Workspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  const T J = differentiate_with_models(u, kind, workspace);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

template <typename T>
T BasicOcp<T>::cost_gradient_stage_factors(ConstVectorRef u, VectorRef gradient,
                                           Workspace& workspace) const {
  require_size(gradient.size(), 2 * horizon(), "gradient");
  if (!is_sum_of_squares()) {
    throw std::invalid_argument("the Gauss-Newton Hessian needs weights that are not negative");
  }
  const T J = differentiate_steps<false>(u, workspace, HessianKind::kGaussNewton);
  gradient_from_adjoints(workspace, gradient);
  return J + add_input_rate_gradient(u, gradient);
}

template <typename T>
T BasicOcp<T>::differentiate_with_models(ConstVectorRef u, HessianKind kind,
                                         Workspace& workspace) const {
  if (kind == HessianKind::kExact) {
    const T J = differentiate_steps<true>(u, workspace, kind);
    compute_stage_models<true>(workspace);
    return J;
  }
  if (!is_sum_of_squares()) {  // tested first: a hot path builds no message
    throw std::invalid_argument("the Gauss-Newton Hessian needs weights that are not negative");
  }
  const T J = differentiate_steps<false>(u, workspace, kind);
  compute_stage_models<false>(workspace);
  return J;
}

// With S_k = dx_k/dU, Z_k = dz_k/dU = [S_k-1; E_k], G_k the stage Hessian
// and H_k,i the Hessian of step output i, the exact Hessian is
//   sum_k Z_k^T M_k Z_k,  M_k = A_k^T G_k A_k + sum_i mu_k,i H_k,i,  A_k = dF/dz.
// Only the dp and omega outputs have a Hessian (rows alpha are linear).
// Gauss-Newton keeps M_k = A_k^T G_k A_k with G_k's own Gauss-Newton
// Hessian: then the sum is sum_k S_k^T G_k S_k, positive semidefinite.
template <typename T>
template <bool kStepCurvature>
void BasicOcp<T>::compute_stage_models(Workspace& workspace) const {
  for (typename Workspace::Step& step : workspace.steps_) {
    step.model = step.jacobian.transpose() * step.stage_hessian * step.jacobian;
    if constexpr (kStepCurvature) {
      step.model += step.adjoint[kPressure] * step.hessian_dp;
      step.model += step.adjoint[kOmegaM] * step.hessian_omega;
    }
  }
}

// Z_k has one 6 x 2 block per input step i <= k ([S_k-1,i; 0] for i < k,
// [0; I] for i = k), so the sum is built from fixed-size 2 x 2 blocks.
template <typename T>
void BasicOcp<T>::assemble_hessian(Workspace& workspace, MatrixRef hessian) const {
  const int N = horizon();
  auto& S = workspace.sensitivities_;  // S[i] = d x_k / d u_i+1 (4 x 2)
  auto& W = workspace.weighted_;       // W[i] = M_k Z_k,i (6 x 2)
  hessian.setZero();
  for (int k = 1; k <= N; ++k) {
    const typename Workspace::Step& step = workspace.steps_[k - 1];
    const Matrix6Of<T>& M = step.model;
    for (int i = 0; i < k - 1; ++i) W[i].noalias() = M.template leftCols<4>() * S[i];
    W[k - 1] = M.template rightCols<2>();
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i <= j; ++i) {
        // Z_k,i^T W_j, with Z_k,i = [S_i; 0] or [0; I].
        using Matrix2 = Eigen::Matrix<T, 2, 2>;
        const Matrix2 block = i < k - 1 ? Matrix2(S[i].transpose() * W[j].template topRows<4>())
                                        : Matrix2(W[j].template bottomRows<2>());
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b < 2; ++b) hessian(a * N + i, b * N + j) += block(a, b);
        }
      }
    }
    for (int i = 0; i < k - 1; ++i) S[i] = step.jacobian.template leftCols<4>() * S[i];
    S[k - 1] = step.jacobian.template rightCols<2>();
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

template <typename T>
T BasicOcp<T>::cost_gradient(const Vector& u, Vector& gradient) const {
  Workspace workspace(horizon());
  gradient.resize(2 * horizon());
  return cost_gradient(u, gradient, workspace);
}

template <typename T>
T BasicOcp<T>::cost_gradient_hessian(const Vector& u, Vector& gradient,
                                     MatrixOf<T>& hessian) const {
  return allocating_dense_derivatives(u, gradient, hessian, HessianKind::kExact);
}

template <typename T>
T BasicOcp<T>::cost_gradient_gauss_newton(const Vector& u, Vector& gradient,
                                          MatrixOf<T>& hessian) const {
  return allocating_dense_derivatives(u, gradient, hessian, HessianKind::kGaussNewton);
}

template <typename T>
T BasicOcp<T>::allocating_dense_derivatives(const Vector& u, Vector& gradient, MatrixOf<T>& hessian,
                                            HessianKind kind) const {
  Workspace workspace(horizon());
  gradient.resize(2 * horizon());
  hessian.resize(2 * horizon(), 2 * horizon());
  return dense_derivatives(u, gradient, hessian, kind, workspace);
}

template <typename T>
T BasicOcp<T>::stability_criterion(ConstVectorRef u, T reference_now) const {
  require_inputs(u);
  const Point<T> x0 = point(x0_);
  const T V_0 = hst::stage_cost(cost_, coefficients_, exogenous_, x0.x, x0.d, reference_now);
  T S = 0;
  along_prediction(u.data(), [&](const Point<T>& x, int k) { S += stage_cost(x, k) - V_0; });
  return S;
}

template <typename T>
typename BasicOcp<T>::Vector BasicOcp<T>::project(ConstVectorRef u) const {
  require_inputs(u);
  return u.cwiseMax(lower_).cwiseMin(upper_);
}

template <typename T>
T BasicOcp<T>::projected_gradient_norm(ConstVectorRef u, ConstVectorRef gradient) const {
  require_inputs(u);
  require_size(gradient.size(), 2 * horizon(), "gradient");
  T sum = 0;  // written out: solvers call this in their loops, without allocating
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const T step = std::clamp(u[i] - gradient[i], lower_[i], upper_[i]) - u[i];
    sum += step * step;
  }
  return std::sqrt(sum);
}

template <typename T>
T BasicOcp<T>::max_bound_violation(ConstVectorRef u) const {
  require_inputs(u);
  const T below = (lower_ - u).cwiseMax(T(0)).maxCoeff();
  const T above = (u - upper_).cwiseMax(T(0)).maxCoeff();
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

template class BasicOcp<double>;
template class BasicOcp<float>;

}  // namespace hst
