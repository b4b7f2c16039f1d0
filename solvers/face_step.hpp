// projected_newton's quadratic model of J at a point, m(d) = g.d + d.H d / 2,
// and the Newton step on one face of the box: (H_FF + tau I) p = r over the
// free variables F, the held ones fixed. H is the dense 2N x 2N Hessian
// (a Cholesky factorisation, O(N^3)) or its stage form (a Riccati recursion,
// O(N), stage_form.hpp; no 2N x 2N matrix is formed). Storage is sized once
// for a horizon, with at most kMax entries per side: fixed capacity for
// small horizons (no heap at all), dynamic otherwise.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/ocp.hpp"
#include "solvers/face_border.hpp"
#include "solvers/stage_form.hpp"

namespace hst {

template <int kMax>
class FaceStep {
 public:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
  using Indices = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMax, 1>;

  // Growths of tau (times 4 each) before giving up: from 1e-8 of the largest
  // pivot, 64 reach 3e30 of it, past any finite H's need (its order times
  // 2N); only an overflowing H exhausts them.
  static constexpr int kMaxRegularisations = 64;

  FaceStep(int horizon, bool structured)
      : structured_(structured),
        n_(2 * horizon),
        workspace_(horizon),
        H_(structured ? 0 : n_, structured ? 0 : n_),
        factor_(structured ? 0 : n_, structured ? 0 : n_),
        inverse_pivot_(n_),
        scratch_(n_),
        factorised_held_(n_),
        border_(structured ? n_ : 0),
        stages_(structured ? horizon : 0),
        rate_stages_(structured ? horizon : 0) {}

  int horizon() const { return workspace_.horizon(); }
  bool structured() const { return structured_; }
  // The variables held beyond the Riccati factors' face, by a border.
  int bordered() const { return border_.size(); }

  // J and g at u, and the model's H there (of `kind`); with_hessian false
  // leaves the model as it was (a chord step keeps the previous point's H).
  double evaluate(const Ocp& ocp, const Vector& u, Vector& g, bool with_hessian, HessianKind kind) {
    if (!with_hessian) return ocp.cost_gradient(u, g, workspace_);
    rate_ = ocp.has_input_rate();
    if (!structured_) {
      return kind == HessianKind::kExact ? ocp.cost_gradient_hessian(u, g, H_, workspace_)
                                         : ocp.cost_gradient_gauss_newton(u, g, H_, workspace_);
    }
    factorised_tau_ = -1.0;  // a new stage form
    border_.clear();
    if (kind == HessianKind::kGaussNewton && !rate_) {
      const double J = ocp.cost_gradient_stage_factors(u, g, workspace_);
      stages_.load_gauss_newton(workspace_);
      return J;
    }
    const double J = ocp.cost_gradient_stage_hessians(u, g, kind, workspace_);
    on_stages([&](auto& stages) { stages.load(ocp, workspace_); });
    return J;
  }

  bool is_finite() {
    if (!structured_) return H_.allFinite();
    return on_stages([](const auto& stages) { return stages.is_finite(); });
  }

  // out = H v.
  void multiply(const Vector& v, Vector& out) {
    if (!structured_) {
      out.noalias() = H_ * v;
      return;
    }
    on_stages([&](auto& stages) { stages.multiply(v, out); });
  }

  // The smallest tau of the safeguard's sequence for which H_FF + tau I is
  // positive definite on the face (held[i] nonzero: i is held; free lists
  // the other free_count variables in order), with that factorisation kept
  // for solve(). NaN after kMaxRegularisations growths.
  double regularise(const Indices& held, const Indices& free, int free_count) {
    return structured_ ? riccati_regularise(held) : dense_regularise(free, free_count);
  }

  // Factorises H_FF + tau I on the face; false where it is not positive
  // definite. On the Riccati factors' face with a few more variables held,
  // a border to them (face_border.hpp), where that costs less.
  bool factorise(const Indices& held, const Indices& free, int free_count, double tau) {
    if (!structured_) return dense_factorise(free, free_count, tau) < 0;
    // A stage's factorisation costs about 4.5 of its solves (660 and 145
    // instructions): a border column, one solve, is worth it while the
    // columns cost less than the stages to factorise again.
    const int columns_worth = 4 * (last_changed_stage(held) + 1) / horizon();
    if (tau == factorised_tau_ && columns_worth > 0 &&
        border_.extend_to(held, factorised_held_, columns_worth,
                          [&](Vector& v) { factored_solve(v); })) {
      return true;
    }
    return riccati_factorise(held, tau) < 0;
  }

  // rhs <- (H_FF + tau I)^-1 rhs on its first free_count entries (free
  // order), with the last successful factorisation.
  void solve(const Indices& free, int free_count, Vector& rhs) {
    if (!structured_) {
      dense_solve(free_count, rhs);
      return;
    }
    scratch_.setZero();
    for (int a = 0; a < free_count; ++a) scratch_[free[a]] = rhs[a];
    factored_solve(scratch_);
    border_.correct(scratch_);
    for (int a = 0; a < free_count; ++a) rhs[a] = scratch_[free[a]];
  }

 private:
  // The stage form in use: with the previous input in the stage state when
  // the input-rate term is on (stage_form.hpp).
  template <typename F>
  decltype(auto) on_stages(F&& f) {
    return rate_ ? f(rate_stages_) : f(stages_);
  }

  // Nocedal and Wright, Alg. 3.3: tau = 0, or beta minus the least diagonal
  // entry, then times 4, here also at least the shift a failed
  // factorisation proves necessary.
  double dense_regularise(const Indices& free, int free_count) {
    double min_diagonal = std::numeric_limits<double>::infinity(), max_diagonal = 0.0;
    for (int a = 0; a < free_count; ++a) {
      const double h = H_(free[a], free[a]);
      min_diagonal = std::min(min_diagonal, h);
      max_diagonal = std::max(max_diagonal, std::abs(h));
    }
    // A small start for tau: the diagonal spans decades here, and a tau of
    // 1e-3 of its largest entry would flatten the weakly curved directions.
    const double beta = std::max(1e-8 * max_diagonal, 1e-12);
    double tau = min_diagonal > 0.0 ? 0.0 : beta - min_diagonal;
    for (int tries = 0, failed; (failed = dense_factorise(free, free_count, tau)) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nan("");
      tau = std::max({4.0 * tau, beta, tau + necessary_shift(failed)});
    }
    return tau;
  }

  // Cholesky factor L of H_FF + tau I in the lower triangle of factor_, or
  // the column where it fails (-1 on success). Written out, column by column
  // with independent updates: at these sizes a general library call costs
  // more than the arithmetic.
  int dense_factorise(const Indices& free, int free_count, double tau) {
    for (int b = 0; b < free_count; ++b) {
      for (int a = b; a < free_count; ++a) factor_(a, b) = H_(free[a], free[b]);
      factor_(b, b) += tau;
    }
    for (int j = 0; j < free_count; ++j) {
      if (!(factor_(j, j) > 0.0)) return j;
      const double pivot = std::sqrt(factor_(j, j));
      factor_(j, j) = pivot;
      inverse_pivot_[j] = 1.0 / pivot;  // divisions are slow: one per column
      for (int i = j + 1; i < free_count; ++i) factor_(i, j) *= inverse_pivot_[j];
      for (int k = j + 1; k < free_count; ++k) {
        const double l_kj = factor_(k, j);
        for (int i = k; i < free_count; ++i) factor_(i, k) -= factor_(i, j) * l_kj;
      }
    }
    return -1;
  }

  // After the factorisation failed at column j with pivot p <= 0: with A the
  // leading j + 1 block and v = [-A_j^-1 b; 1] (b its last column above the
  // diagonal), v.A v = p, so lambda_min <= p / |v|^2 and the shift must grow
  // by at least -p / |v|^2. A_j^-1 b = L_j^-T l, with l row j of L.
  double necessary_shift(int j) {
    double norm2 = 1.0;
    for (int i = j - 1; i >= 0; --i) {
      double w = factor_(j, i);
      for (int k = i + 1; k < j; ++k) w -= factor_(k, i) * scratch_[k];
      scratch_[i] = w * inverse_pivot_[i];
      norm2 += scratch_[i] * scratch_[i];
    }
    return -factor_(j, j) / norm2;
  }

  // rhs <- (L L^T)^-1 rhs on the first free_count entries.
  void dense_solve(int free_count, Vector& rhs) const {
    for (int i = 0; i < free_count; ++i) {
      double sum = rhs[i];
      for (int k = 0; k < i; ++k) sum -= factor_(i, k) * rhs[k];
      rhs[i] = sum * inverse_pivot_[i];
    }
    for (int i = free_count - 1; i >= 0; --i) {
      double sum = rhs[i];
      for (int k = i + 1; k < free_count; ++k) sum -= factor_(k, i) * rhs[k];
      rhs[i] = sum * inverse_pivot_[i];
    }
  }

  // With the same stage form and tau as the last factorisation, only the
  // last stage whose held inputs changed and the stages before it are
  // factorised again: the others' factors are as they were (a face change,
  // or a chord step on the same face). Returns -1, or the stage whose Q_FF
  // is not positive definite.
  int riccati_factorise(const Indices& held, double tau) {
    const int N = horizon();
    const int first = tau == factorised_tau_ ? last_changed_stage(held) : N - 1;
    border_.clear();
    factorised_tau_ = -1.0;  // until this factorisation succeeds
    factorised_held_ = held;
    if (first == N - 1) largest_pivot_ = 0.0;
    const int failed =
        on_stages([&](auto& stages) { return stages.factorise(first, held, tau, largest_pivot_); });
    if (failed < 0) factorised_tau_ = tau;
    return failed;
  }

  // The last stage whose held inputs differ from the factors' face, or -1.
  int last_changed_stage(const Indices& held) const {
    const int N = horizon();
    int k = N - 1;
    while (k >= 0 && held[k] == factorised_held_[k] && held[N + k] == factorised_held_[N + k]) --k;
    return k;
  }

  // v <- the solve on the factors' face (zero at its held variables).
  void factored_solve(Vector& v) {
    on_stages([&](auto& stages) { stages.solve(v); });
  }

  // 0, then from 1e-8 of the largest pivot seen, times 4 until every
  // stage's Q_FF is positive definite.
  double riccati_regularise(const Indices& held) {
    double tau = 0.0;
    for (int tries = 0; riccati_factorise(held, tau) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nan("");
      tau = std::max(4.0 * tau, std::max(1e-8 * largest_pivot_, 1e-12));
    }
    return tau;
  }

  bool structured_;
  int n_;
  OcpWorkspace workspace_;
  Matrix H_;
  Matrix factor_;
  Vector inverse_pivot_;
  Vector scratch_;  // the shift's solve, and a vector over all 2N inputs for the Riccati sweeps
  Indices factorised_held_;  // the face of the Riccati factors
  FaceBorder<kMax> border_;  // variables held since they were formed
  StageForm<4> stages_;
  StageForm<6> rate_stages_;  // in use when the input-rate term is on
  bool rate_ = false;
  double largest_pivot_ = 0.0;
  double factorised_tau_ = -1.0;  // of the Riccati factors; -1: there are none
};

}  // namespace hst
