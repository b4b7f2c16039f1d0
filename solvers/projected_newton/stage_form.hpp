// The Hessian in stage form, and the Riccati recursion that solves a face on it.
//
// H = sum_k Z_k^T M_k Z_k (core/ocp.hpp); the recursion is O(N), as HPIPM
// does for SQP. The stage state s_k is x_k (NS = 4), or [x_k; u_k]
// (NS = 6) when the input-rate term couples neighbouring inputs: its Hessian
// 2 w_a D^T D is then a constant block on (u_k-1, u_k) of each stage model,
// and the recursion stays block-diagonal in the stages.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/ocp.hpp"

namespace hst::projected_newton {

template <typename T, int NS>
class StageForm {
  static_assert(NS == 4 || NS == 6, "the stage state is x, or x with the last input");

 public:
  static constexpr int NZ = NS + 2;  // z_k = [s_k-1; u_k]
  using StateVector = Eigen::Matrix<T, NS, 1>;
  using ZVector = Eigen::Matrix<T, NZ, 1>;

  explicit StageForm(int horizon) : stages_(horizon) {}
  int horizon() const { return static_cast<int>(stages_.size()); }

  // Copies the stage form of the workspace's last evaluation (a chord step's
  // evaluation overwrites the workspace), with the input-rate block for NS = 6.
  void load(const BasicOcp<T>& ocp, const BasicOcpWorkspace<T>& workspace) {
    T probe = T(0);  // 0 x is 0, or NaN where x is not finite
    for (int k = 1; k <= horizon(); ++k) {
      Stage& stage = stages_[k - 1];
      if constexpr (NS == 4) {
        stage.jacobian = workspace.step_jacobian(k);
        stage.model = workspace.stage_model(k);
      } else {
        load_with_previous_input(ocp, workspace.step_jacobian(k), workspace.stage_model(k), stage);
      }
      probe += (stage.model.array() * T(0)).sum() + (stage.jacobian.array() * T(0)).sum();
    }
    finite_ = probe == T(0);
    factored_ = false;
  }

  // The Gauss-Newton form by its factors (Ocp::cost_gradient_stage_factors):
  // each stage keeps dF/dz and G_k, M_k = A^T G_k A is never formed, and the
  // recursion forms A^T (P + G_k) A in its place. Saves forming M_k and a
  // third of H v (docs/solvers.md).
  void load_gauss_newton(const BasicOcpWorkspace<T>& workspace) {
    static_assert(NS == 4, "the input-rate term has no such factors");
    T probe = T(0);
    for (int k = 1; k <= horizon(); ++k) {
      Stage& stage = stages_[k - 1];
      stage.jacobian = workspace.step_jacobian(k);
      cost_hessian(stage) = workspace.stage_cost_hessian(k);
      probe += (cost_hessian(stage).array() * T(0)).sum() + (stage.jacobian.array() * T(0)).sum();
    }
    finite_ = probe == T(0);
    factored_ = true;
  }

  // Whether every stage's model and Jacobian are finite (found by load).
  bool is_finite() const { return finite_; }

  // out = H v: a forward sweep of z_k = Z_k v and w_k = M_k z_k, then an
  // adjoint sweep of sum_k Z_k^T w_k. v and out are over the 2N inputs.
  template <typename Vector>
  void multiply(const Vector& v, Vector& out) {
    if (factored_) return multiply_gauss_newton(v, out);
    const int N = horizon();
    StateVector ds = StateVector::Zero();  // s_0 is data
    ZVector z;
    for (int k = 0; k < N; ++k) {
      Stage& stage = stages_[k];
      z << ds, v[k], v[N + k];
      stage.w.noalias() = stage.model.lazyProduct(z);  // a general GEMV costs more at 8 x 8
      ds = forward(stage, z);
    }
    StateVector mu = StateVector::Zero();  // d (sum_j>k w_j . z_j) / d ds_k
    for (int k = N - 1; k >= 0; --k) {
      const Stage& stage = stages_[k];
      const ZVector r = stage.w + adjoint(stage, mu);
      out[k] = r[NS];
      out[N + k] = r[NS + 1];
      mu = r.template head<NS>();
    }
  }

  // Factorises stages first, first - 1, .., 0 of H_FF + tau I, the held
  // inputs (held[k], held[N + k] nonzero) fixed: a block LDL^T of the reduced
  // Hessian from the last stage, positive definite exactly when every
  // stage's Q_FF is. Stages after `first` keep their factors. Returns -1, or
  // the stage whose Q_FF is not positive definite; largest_pivot grows to
  // the largest |Q_uu| diagonal seen.
  template <typename Held>
  int factorise(int first, const Held& held, T tau, T& largest_pivot) {
    const int N = horizon();
    // V_k(ds) = ds.P ds / 2 + ..., from the stage after `first`.
    StateMatrix P = first == N - 1 ? StateMatrix::Zero() : stages_[first + 1].P;
    const bool factored = factored_;
    for (int k = first; k >= 0; --k) {
      Stage& stage = stages_[k];
      // Q = M + A^T P A; only its lower triangle is read (Q is symmetric).
      // The 8 x 8 stages add only the blocks that P reaches; the 6 x 6 ones
      // are as fast in full. The factored form overwrites the copy of M
      // rather than taking a path of its own (docs/solvers.md).
      ZMatrix Q = stage.model;
      if constexpr (NS == 6) {
        add_previous_input_congruence(stage, P, Q);
      } else if (factored) {  // Q = A^T (P + G) A, M = A^T G A unformed
        const StateMatrix PG = P + cost_hessian(stage);
        Q.noalias() = stage.jacobian.transpose() * PG * stage.jacobian;
      } else {
        Q.noalias() += stage.jacobian.transpose() * P * stage.jacobian;
      }
      Eigen::Matrix<T, 2, 2> Quu =
          Q.template bottomRightCorner<2, 2>().template selfadjointView<Eigen::Lower>();
      largest_pivot = std::max({largest_pivot, std::abs(Quu(0, 0)), std::abs(Quu(1, 1))});
      const bool free[2] = {held[k] == 0, held[N + k] == 0};
      for (int a = 0; a < 2; ++a) {
        if (free[a]) {
          Quu(a, a) += tau;
        } else {  // a held input: an identity row and column, zeroed in the inverse
          Quu.row(a).setZero();
          Quu.col(a).setZero();
          Quu(a, a) = T(1);
        }
      }
      const T det = Quu(0, 0) * Quu(1, 1) - Quu(0, 1) * Quu(1, 0);
      if (!(Quu(0, 0) > T(0) && Quu(1, 1) > T(0) && det > T(0))) return k;
      stage.Quu_inverse << Quu(1, 1), -Quu(0, 1), -Quu(1, 0), Quu(0, 0);
      stage.Quu_inverse *= T(1) / det;  // one division on the recursion's critical path, not four
      for (int a = 0; a < 2; ++a) {
        if (!free[a]) {
          stage.Quu_inverse.row(a).setZero();
          stage.Quu_inverse.col(a).setZero();
        }
      }
      stage.Qsu = Q.template bottomLeftCorner<2, NS>().transpose();
      stage.K.noalias() = -stage.Quu_inverse * Q.template bottomLeftCorner<2, NS>();
      P = Q.template topLeftCorner<NS, NS>().template selfadjointView<Eigen::Lower>();
      P.noalias() += stage.Qsu * stage.K;
      P = T(0.5) * (P + P.transpose()).eval();
      stage.P = P;
    }
    return -1;
  }

  // With the factors: (H_FF + tau I) p = rhs as the LQ problem
  // min p.H p / 2 - rhs.p with the held inputs at 0. `full` holds rhs over
  // the 2N inputs (0 at held ones) and is overwritten with p: a backward
  // sweep of the linear terms, then a forward sweep with the feedback.
  template <typename Vector>
  void solve(Vector& full) {
    const int N = horizon();
    StateVector p = StateVector::Zero();
    for (int k = N - 1; k >= 0; --k) {
      Stage& stage = stages_[k];
      ZVector q = adjoint(stage, p);
      q[NS] -= full[k];
      q[NS + 1] -= full[N + k];
      stage.k.noalias() = -stage.Quu_inverse * q.template tail<2>();
      p = q.template head<NS>();
      p.noalias() += stage.Qsu * stage.k;
    }
    StateVector ds = StateVector::Zero();
    ZVector z;
    for (int k = 0; k < N; ++k) {
      const Stage& stage = stages_[k];
      const Eigen::Matrix<T, 2, 1> du = stage.K * ds + stage.k;
      full[k] = du[0];
      full[N + k] = du[1];
      z << ds, du;
      ds = forward(stage, z);
    }
  }

 private:
  using StateMatrix = Eigen::Matrix<T, NS, NS>;
  using ZMatrix = Eigen::Matrix<T, NZ, NZ>;
  struct Stage {
    Eigen::Matrix<T, NS, NZ> jacobian;   // ds_k / dz_k
    ZMatrix model;                       // M_k
    ZVector w;                           // M_k z_k, in multiply()
    Eigen::Matrix<T, 2, 2> Quu_inverse;  // of Q_FF, zero rows and columns for held inputs
    Eigen::Matrix<T, NS, 2> Qsu;
    Eigen::Matrix<T, 2, NS> K;  // du = K ds + k
    Eigen::Matrix<T, 2, 1> k;
    StateMatrix P;  // the cost-to-go's Hessian from this stage on
  };

  // ds_k = (ds_k / dz_k) z and (ds_k / dz_k)^T mu. With the previous input
  // in the stage state the Jacobian is [[A, 0, B], [0, 0, I]]: only A and B
  // are multiplied (docs/solvers.md).
  static StateVector forward(const Stage& stage, const ZVector& z) {
    if constexpr (NS == 4) {
      return stage.jacobian * z;
    } else {
      StateVector ds;
      ds.template head<4>().noalias() =
          step_a(stage) * z.template head<4>() + step_b(stage) * z.template tail<2>();
      ds.template tail<2>() = z.template tail<2>();
      return ds;
    }
  }
  static ZVector adjoint(const Stage& stage, const StateVector& mu) {
    if constexpr (NS == 4) {
      return stage.jacobian.transpose() * mu;
    } else {
      ZVector q;
      q.template head<4>().noalias() = step_a(stage).transpose() * mu.template head<4>();
      q.template segment<2>(4).setZero();
      q.template tail<2>().noalias() =
          step_b(stage).transpose() * mu.template head<4>() + mu.template tail<2>();
      return q;
    }
  }
  static auto step_a(const Stage& stage) { return stage.jacobian.template topLeftCorner<4, 4>(); }
  static auto step_b(const Stage& stage) { return stage.jacobian.template topRightCorner<4, 2>(); }

  // Q += J^T P J in Q's lower triangle for J = [[A, 0, B], [0, 0, I]]: only
  // the blocks of x_k-1 and u_k change (u_k-1 does not reach s_k).
  static void add_previous_input_congruence(const Stage& stage, const StateMatrix& P, ZMatrix& Q) {
    const auto A = step_a(stage);
    const auto B = step_b(stage);
    const Eigen::Matrix<T, 4, 4> PA = P.template topLeftCorner<4, 4>() * A;
    const Eigen::Matrix<T, 4, 2> PB =
        P.template topLeftCorner<4, 4>() * B + P.template topRightCorner<4, 2>();
    Q.template topLeftCorner<4, 4>().noalias() += A.transpose() * PA;
    Q.template block<2, 4>(6, 0).noalias() += PB.transpose() * A;
    Q.template bottomRightCorner<2, 2>().noalias() += B.transpose() * PB +
                                                      P.template bottomLeftCorner<2, 4>() * B +
                                                      P.template bottomRightCorner<2, 2>();
  }

  // z_k = [x_k-1; u_k-1; u_k], s_k = [x_k; u_k]: the step's Jacobian
  // [[A, 0, B], [0, 0, I]], and M_k on (x_k-1, u_k) plus the input-rate term
  // w_a (u_a,k - u_a,k-1)^2 of both inputs (Hessian 2 w_a [1 -1; -1 1]).
  static void load_with_previous_input(const BasicOcp<T>& ocp, const Matrix46Of<T>& jacobian,
                                       const Matrix6Of<T>& model, Stage& stage) {
    stage.jacobian.setZero();
    stage.jacobian.template topLeftCorner<4, 4>() = jacobian.template leftCols<4>();
    stage.jacobian.template topRightCorner<4, 2>() = jacobian.template rightCols<2>();
    stage.jacobian.template bottomRightCorner<2, 2>().setIdentity();
    const int x[6] = {0, 1, 2, 3, 6, 7};  // where z's entries of M_k go
    stage.model.setZero();
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) stage.model(x[i], x[j]) = model(i, j);
    }
    for (int a = 0; a < 2; ++a) {
      const T curvature = T(2) * ocp.input_rate_weight(a);
      stage.model(4 + a, 4 + a) += curvature;
      stage.model(6 + a, 6 + a) += curvature;
      stage.model(4 + a, 6 + a) -= curvature;
      stage.model(6 + a, 4 + a) -= curvature;
    }
  }

  // In the factored Gauss-Newton form, G_k in the leading block of the
  // model's storage (M_k itself is not formed).
  static auto cost_hessian(Stage& stage) { return stage.model.template topLeftCorner<NS, NS>(); }

  // H v = sum_k S_k^T G_k S_k v, S_k = dx_k/dU: ds_k = A_k ds_k-1 + B_k v_k
  // and y_k = G_k ds_k forwards (into w), then lambda_k = y_k +
  // A_k+1^T lambda_k+1 and out_k = B_k^T lambda_k backwards.
  // Out of line from an experiment that changed no count; the baseline was
  // taken so.
  template <typename Vector>
  [[gnu::noinline]] void multiply_gauss_newton(const Vector& v, Vector& out) {
    const int N = horizon();
    StateVector ds = StateVector::Zero();
    ZVector z;
    for (int k = 0; k < N; ++k) {
      Stage& stage = stages_[k];
      z << ds, v[k], v[N + k];
      ds.noalias() = stage.jacobian * z;
      stage.w.template head<NS>().noalias() = cost_hessian(stage) * ds;
    }
    StateVector lambda = StateVector::Zero();
    for (int k = N - 1; k >= 0; --k) {
      const Stage& stage = stages_[k];
      lambda += stage.w.template head<NS>();
      const Eigen::Matrix<T, 2, 1> r = stage.jacobian.template rightCols<2>().transpose() * lambda;
      out[k] = r[0];
      out[N + k] = r[1];
      lambda = (stage.jacobian.template leftCols<NS>().transpose() * lambda).eval();
    }
  }

  std::vector<Stage> stages_;
  bool factored_ = false;  // the Gauss-Newton form by its factors
  bool finite_ = true;
};

}  // namespace hst::projected_newton
