// The NMPC optimal control problem on the 2N stacked inputs
// U = [u_M,1 .. u_M,N, u_P,1 .. u_P,N] (eq. 14): prediction x_k = F(x_k-1, u_k)
// from the current estimate x_0 with the chosen discretisation (eq. 12-13 for
// Euler-Heun), J(U) = sum_k V(x_k, r_k) (eq. 10, 29) plus the input-rate
// term when its weights are on (cost.hpp), box bounds
// u_M in [eps_M, 1], u_P in [-1, 1]. Exogenous signals are held constant over
// the horizon (eq. 20).
//
// BasicOcp<T> evaluates all of it in the real type T: Ocp (double) is the
// problem every solver is given and judged on; BasicOcp<float> is the same
// problem rounded to single precision, for solvers run in single precision
// on a controller whose FPU has no double (docs/solvers.md, "Single
// precision").
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/cost.hpp"
#include "core/cost_derivatives.hpp"
#include "core/discretisation.hpp"
#include "core/inline.hpp"
#include "core/model.hpp"
#include "core/step_jet.hpp"

namespace hst {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

// The longest horizon a file may ask for: the dense solvers hold (2N)^2
// numbers and factorise them each iteration, and at Ts = 50 ms it is a
// 10 s prediction, far past the rig's time constants.
inline constexpr int kMaxHorizon = 200;
// The longest sampling time a file may ask for: the rig's pressure mode is
// near 11.5 rad/s, so one step of a second already spans two of its periods.
inline constexpr double kMaxSamplingTime = 1.0;

struct OcpDefinition {
  HstParameters parameters = rostock_like();
  CostOptions cost;
  int horizon = 5;
  double sampling_time_s = 0.05;
  Discretisation discretisation = Discretisation::kHeun;
  State<double> x0 = State<double>::Zero();
  Exogenous exogenous;
  Eigen::VectorXd reference;  // r_1 .. r_N
  // u_0 of the input-rate term: the input applied at the previous sample
  // (the closed loop's held input; the rig's start, full motor displacement
  // and the pump at zero, by default).
  Input<double> previous_input = Input<double>(1.0, 0.0);
};

template <typename T>
using VectorOf = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using MatrixOf = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

// Scratch space for derivative evaluations, sized once for a horizon so that
// solvers evaluate derivatives in their iteration loops without allocating.
template <typename T>
class BasicOcpWorkspace {
 public:
  explicit BasicOcpWorkspace(int horizon)
      : steps_(horizon), sensitivities_(horizon), weighted_(horizon) {}
  int horizon() const { return static_cast<int>(steps_.size()); }

  // After Ocp::cost_gradient_stage_hessians: step k = 1..N's Jacobian
  // dF/dz and the Hessian M_k of J's stage k in z = [x_k-1; u_k] (ocp.cpp).
  const Matrix46Of<T>& step_jacobian(int k) const { return steps_[k - 1].jacobian; }
  const Matrix6Of<T>& stage_model(int k) const { return steps_[k - 1].model; }
  // After Ocp::cost_gradient_stage_factors: the Gauss-Newton Hessian G_k of
  // stage k's cost in x_k, so that M_k = (dF/dz)^T G_k dF/dz (not formed).
  const Eigen::Matrix<T, 4, 4>& stage_cost_hessian(int k) const {
    return steps_[k - 1].stage_hessian;
  }

 private:
  template <typename>
  friend class BasicOcp;
  struct Step {
    Matrix46Of<T> jacobian;  // dF/dz at step k, z = [x_k-1; u_k]
    Matrix6Of<T> hessian_dp, hessian_omega;
    State<T> stage_gradient;
    Eigen::Matrix<T, 4, 4> stage_hessian;
    State<T> adjoint;    // dJ/dx_k
    Matrix6Of<T> model;  // M_k
  };
  std::vector<Step> steps_;
  // Per input step: d x_k / d u_i (4 x 2), and M_k times its block of dz_k/dU.
  std::vector<Eigen::Matrix<T, 4, 2>> sensitivities_;
  std::vector<Eigen::Matrix<T, 6, 2>> weighted_;
};
using OcpWorkspace = BasicOcpWorkspace<double>;

template <typename T>
class BasicOcp {
 public:
  using Real = T;
  using Vector = VectorOf<T>;
  using ConstVectorRef = Eigen::Ref<const Vector>;
  using VectorRef = Eigen::Ref<Vector>;
  using MatrixRef = Eigen::Ref<MatrixOf<T>>;
  using Workspace = BasicOcpWorkspace<T>;

  // Throws std::invalid_argument on an inconsistent definition (N < 1,
  // reference length != N, a non-finite value). Every entry point that takes
  // the inputs U throws std::invalid_argument unless U has 2N entries.
  explicit BasicOcp(OcpDefinition definition);

  // Whether `next` is this problem at another NMPC step: the same model,
  // cost, horizon, sampling time and discretisation.
  bool has_structure_of(const OcpDefinition& next) const;
  // The next step's problem in place, without allocating: the initial
  // state, pump speed and disturbances, reference window and previous
  // input of `next`, checked as the constructor checks them. Throws
  // std::invalid_argument unless has_structure_of(next).
  void update_step(const OcpDefinition& next);

  const OcpDefinition& definition() const { return definition_; }
  // The definition's x0 and previous input in T: a float solve reads these,
  // never the definition's doubles.
  const State<T>& x0() const { return x0_; }
  const Input<T>& previous_input() const { return previous_input_; }
  int horizon() const { return definition_.horizon; }
  int num_variables() const { return 2 * definition_.horizon; }
  const Vector& lower_bounds() const { return lower_; }
  const Vector& upper_bounds() const { return upper_; }

  // Building blocks, exposed for solvers that exploit the horizon structure:
  // a state with its displacement factors, one step of the prediction, and
  // stage k = 1..N of J. Each predicted state is evaluated exactly once.
  template <typename Scalar>
  struct Point {
    State<Scalar> x;
    Displacements<Scalar> d;
  };

  template <typename Scalar>
  Point<Scalar> point(const State<Scalar>& x) const {
    return {x, displacements(coefficients_, x)};
  }
  template <typename Scalar, typename InputScalar>
  Point<Scalar> step(const Point<Scalar>& from, const Input<InputScalar>& u) const {
    const BasicExogenous<T>& e = exogenous_;
    const auto f = [&](const State<Scalar>& s) { return dynamics(coefficients_, s, u, e); };
    const State<Scalar> k1 = dynamics(coefficients_, from.x, from.d, u, e.omega_P, e.q_U, e.tau_U);
    return point(integrate_step(definition_.discretisation, f, from.x, k1, sampling_time_));
  }
  Point<T> step(const Point<T>& from, T u_M, T u_P) const { return step(from, Input<T>(u_M, u_P)); }
  template <typename Scalar>
  Scalar stage_cost(const Point<Scalar>& at, int k) const {
    return hst::stage_cost(cost_, coefficients_, exogenous_, at.x, at.d, reference_[k - 1]);
  }

  // J = |rho|^2 holds when no weight is negative (files refuse negative
  // weights; tests build negative curvature with them).
  bool is_sum_of_squares() const { return sum_of_squares_; }
  template <typename Scalar>
  Eigen::Matrix<Scalar, 4, 1> stage_residuals(const Point<Scalar>& at, int k) const {
    return hst::stage_residuals(cost_, coefficients_, exogenous_, at.x, at.d, reference_[k - 1]);
  }
  // The prediction for the 2N inputs at `u`, in any scalar: at_stage(x_k, k)
  // for k = 1 .. N, each state computed once (J, rho, eq. 18 and x_1..N).
  template <typename Scalar, typename AtStage>
  void along_prediction(const Scalar* u, AtStage&& at_stage) const {
    const int N = horizon();
    Point<Scalar> x = point(State<Scalar>(x0_.template cast<Scalar>()));
    for (int k = 1; k <= N; ++k) {
      x = step(x, Input<Scalar>(u[k - 1], u[N + k - 1]));
      at_stage(x, k);
    }
  }
  // The input-rate term: w_a for input a (0: u_M, 1: u_P), and
  // at(a, k, u_a,k - u_a,k-1) for every input and step k = 1..N, with
  // u_a,0 = previous_input[a].
  bool has_input_rate() const { return input_rate_weight(0) != 0 || input_rate_weight(1) != 0; }
  T input_rate_weight(int a) const { return a == 0 ? cost_.weights.w_du_M : cost_.weights.w_du_P; }
  template <typename Scalar, typename AtIncrement>
  void along_increments(const Scalar* u, AtIncrement&& at) const {
    const int N = horizon();
    for (int a = 0; a < 2; ++a) {
      Scalar before = Scalar(previous_input_[a]);
      for (int k = 1; k <= N; ++k) {
        const Scalar& now = u[a * N + k - 1];
        at(a, k, now - before);
        before = now;
      }
    }
  }
  T input_rate_cost(ConstVectorRef u) const;

  // rho(U): num_residuals() residuals with J = |rho|^2. rho[4 (k - 1) + i] is
  // the error i of stage k (cost.hpp); with the input-rate term on, the 2N
  // increments sqrt(w_a) (u_a,k - u_a,k-1) follow, u_M's first. Any scalar:
  // Ceres differentiates it.
  int num_residuals() const { return (has_input_rate() ? 6 : 4) * horizon(); }
  template <typename Scalar>
  void residuals(const Scalar* u, Scalar* rho) const {
    along_prediction(u, [&](const Point<Scalar>& x, int k) {
      Eigen::Map<Eigen::Matrix<Scalar, 4, 1>>(rho + 4 * (k - 1)) = stage_residuals(x, k);
    });
    if (!has_input_rate()) return;
    const int N = horizon();
    along_increments(u, [&](int a, int k, const Scalar& increment) {
      rho[4 * N + a * N + k - 1] = std::sqrt(input_rate_weight(a)) * increment;
    });
  }

  // x_1 .. x_N for the inputs U.
  std::vector<State<T>> predict(ConstVectorRef u) const;

  // Flattened where declared: on a template, GCC reads the attribute there.
  HST_FLATTEN T cost(ConstVectorRef u) const;
  // Exact derivatives: each step and stage differentiated exactly
  // (step_jet.hpp, cost_derivatives.hpp), chained over the horizon by forward
  // sensitivities and an adjoint sweep. With a workspace, the outputs must
  // have size 2N and nothing is allocated; without, they are resized.
  T cost_gradient(ConstVectorRef u, VectorRef gradient, Workspace& workspace) const;
  T cost_gradient_hessian(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                          Workspace& workspace) const;
  T cost_gradient(const Vector& u, Vector& gradient) const;
  T cost_gradient_hessian(const Vector& u, Vector& gradient, MatrixOf<T>& hessian) const;
  // J is a weighted sum of squares of functions of x_1 .. x_N: its
  // Gauss-Newton Hessian, 2 sum_k S_k^T (sum_i w_i grad r_i grad r_i^T) S_k
  // with S_k = dx_k/dU, needs first derivatives only and is positive
  // semidefinite. The gradient is exact. Throws std::invalid_argument
  // unless is_sum_of_squares().
  T cost_gradient_gauss_newton(ConstVectorRef u, VectorRef gradient, MatrixRef hessian,
                               Workspace& workspace) const;
  T cost_gradient_gauss_newton(const Vector& u, Vector& gradient, MatrixOf<T>& hessian) const;
  // The Hessian in stage form, for solvers that exploit the horizon's
  // structure: H = sum_k Z_k^T M_k Z_k with Z_k = dz_k/dU, M_k and dF/dz
  // left in the workspace (OcpWorkspace::stage_model, step_jacobian). O(N).
  // The gradient and J include the input-rate term; the stage form does
  // not: that term's Hessian is the constant 2 w_a D^T D on each input's
  // increments (input_rate_weight).
  T cost_gradient_stage_hessians(ConstVectorRef u, VectorRef gradient, HessianKind kind,
                                 Workspace& workspace) const;
  // The Gauss-Newton stage form by its factors: step_jacobian and
  // stage_cost_hessian, M_k = A_k^T G_k A_k left unformed (a Riccati
  // recursion needs only A_k^T (P + G_k) A_k). As cost_gradient_gauss_newton
  // otherwise.
  T cost_gradient_stage_factors(ConstVectorRef u, VectorRef gradient, Workspace& workspace) const;

  // Eq. 18 along the prediction for U: sum over i = 1..N of (V_i - V_0),
  // with V_0 the stage cost at x_0 against `reference_now` = r(t).
  T stability_criterion(ConstVectorRef u, T reference_now) const;

  // Euclidean norm of the projected gradient P(U - g) - U: zero exactly at a
  // first-order stationary point of the box-constrained problem.
  T projected_gradient_norm(ConstVectorRef u, ConstVectorRef gradient) const;
  // Largest distance of U outside its bounds (0 when feasible).
  T max_bound_violation(ConstVectorRef u) const;
  Vector project(ConstVectorRef u) const;

 private:
  void require_inputs(ConstVectorRef u) const;  // throws unless u has 2N entries
  // Forward pass: fills the workspace's steps, returns J.
  template <bool kSecondOrder>
  HST_FLATTEN T differentiate_steps(ConstVectorRef u, Workspace& workspace,
                                    HessianKind stage_hessian) const;
  // M_k of every stage, then the sum_k Z_k^T M_k Z_k, from the last forward
  // pass (see ocp.cpp).
  T differentiate_with_models(ConstVectorRef u, HessianKind kind, Workspace& workspace) const;
  template <bool kStepCurvature>
  void compute_stage_models(Workspace& workspace) const;
  void assemble_hessian(Workspace& workspace, MatrixRef hessian) const;
  T dense_derivatives(ConstVectorRef u, VectorRef gradient, MatrixRef hessian, HessianKind kind,
                      Workspace& workspace) const;
  T allocating_dense_derivatives(const Vector& u, Vector& gradient, MatrixOf<T>& hessian,
                                 HessianKind kind) const;
  // Adds the input-rate term's gradient to `gradient` (its Hessian to
  // `hessian`); returns the term.
  T add_input_rate_gradient(ConstVectorRef u, VectorRef gradient) const;
  void add_input_rate_hessian(MatrixRef hessian) const;
  // dJ/dU from the adjoints of the last forward pass.
  void gradient_from_adjoints(const Workspace& workspace, VectorRef gradient) const;

  OcpDefinition definition_;
  // The definition's numbers in T (for double, the same numbers).
  BasicModelCoefficients<T> coefficients_;
  BasicCostOptions<T> cost_;
  BasicExogenous<T> exogenous_;
  State<T> x0_;
  Vector reference_;
  Input<T> previous_input_;
  T sampling_time_;
  Vector lower_;
  Vector upper_;
  // The weights' signs, tested once in double here: a float solve that
  // asks on every derivative evaluation then runs no double arithmetic.
  bool sum_of_squares_;
};
using Ocp = BasicOcp<double>;
extern template class BasicOcp<double>;
extern template class BasicOcp<float>;

// The problem of `definition` in `slot`: updated in place where the slot
// holds the same problem at another step (the closed loop's case), else
// built.
template <typename T>
const BasicOcp<T>& problem_in(std::optional<BasicOcp<T>>& slot, const OcpDefinition& definition) {
  if (slot && slot->has_structure_of(definition)) {
    slot->update_step(definition);
  } else {
    slot.emplace(definition);
  }
  return *slot;
}

// Central-difference gradient and Hessian of J (a check on the exact ones,
// and an option where exact derivatives are not wanted).
double finite_difference_gradient_hessian(const Ocp& ocp, ConstVectorRef u, double h,
                                          Eigen::VectorXd& gradient, Eigen::MatrixXd& hessian);

}  // namespace hst
