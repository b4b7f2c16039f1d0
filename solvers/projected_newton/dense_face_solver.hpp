// The face step by a dense Cholesky factorisation, for short horizons.
//
// The dense 2N x 2N Hessian, H_FF + tau I factorised in O(N^3).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/projected_newton/evaluator.hpp"
#include "solvers/projected_newton/face_solver.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
class DenseFaceSolver final : public FaceSolver<T, kMax> {
 public:
  explicit DenseFaceSolver(int n) : H_(n, n), factor_(n, n), inverse_pivot_(n), scratch_(n) {}

  T evaluate_model(Evaluator<T, kMax>& evaluator, const Vector<T, kMax>& u, Vector<T, kMax>& g,
                   HessianKind kind) override {
    return evaluator.dense_hessian(u, g, kind, H_);
  }

  bool is_finite() const override { return H_.allFinite(); }

  void multiply(const Vector<T, kMax>& v, Vector<T, kMax>& out) override { out.noalias() = H_ * v; }

  // Nocedal and Wright, Alg. 3.3: tau = 0, or beta minus the least diagonal
  // entry, then times 4, here also at least the shift a failed
  // factorisation proves necessary.
  std::optional<T> regularise(const Face<kMax>& face) override {
    T min_diagonal = std::numeric_limits<T>::infinity(), max_diagonal = T(0);
    for (int a = 0; a < face.free_count; ++a) {
      const T h = H_(face.free[a], face.free[a]);
      min_diagonal = std::min(min_diagonal, h);
      max_diagonal = std::max(max_diagonal, std::abs(h));
    }
    // A small start for tau: the diagonal spans decades here, and a tau of
    // 1e-3 of its largest entry would flatten the weakly curved directions.
    const T beta = std::max(T(1e-8) * max_diagonal, T(1e-12));
    T tau = min_diagonal > T(0) ? T(0) : beta - min_diagonal;
    for (int tries = 0, failed; (failed = factorise_at(face, tau)) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nullopt;
      tau = std::max({T(4) * tau, beta, tau + necessary_shift(failed)});
    }
    return tau;
  }

  bool factorise(const Face<kMax>& face, T tau) override { return factorise_at(face, tau) < 0; }

  // rhs <- (L L^T)^-1 rhs on the first free_count entries.
  void solve(const Face<kMax>& face, Vector<T, kMax>& rhs) override {
    const int free_count = face.free_count;
    forward_substitute(rhs, 0, free_count);
    for (int i = free_count - 1; i >= 0; --i) {
      T sum = rhs[i];
      for (int k = i + 1; k < free_count; ++k) sum -= factor_(k, i) * rhs[k];
      rhs[i] = sum * inverse_pivot_[i];
    }
  }

  // 1 / lambda_min of S H_FF S, S = diag(H_FF)^-1/2, is at most its
  // inverse's trace, sum_i h_ii |L^-1 e_i|^2: column by column of L^-1,
  // O(n^3 / 6) against the check's 2 x 41 cost evaluations.
  T scaled_inverse_bound(const Face<kMax>& face) override {
    const int free_count = face.free_count;
    T trace = T(0);
    for (int j = 0; j < free_count; ++j) {  // scratch_ = L^-1 e_j, zero above j
      scratch_.segment(j, free_count - j).setZero();
      scratch_[j] = T(1);
      forward_substitute(scratch_, j, free_count);
      trace += H_(face.free[j], face.free[j]) * scratch_.segment(j, free_count - j).squaredNorm();
    }
    return trace;
  }

 private:
  // v <- L^-1 v on entries from..end-1, v's entries above `from` zero (so
  // that they are skipped).
  void forward_substitute(Vector<T, kMax>& v, int from, int end) const {
    for (int i = from; i < end; ++i) {
      T sum = v[i];
      for (int k = from; k < i; ++k) sum -= factor_(i, k) * v[k];
      v[i] = sum * inverse_pivot_[i];
    }
  }

  // Cholesky factor L of H_FF + tau I in the lower triangle of factor_, or
  // the column where it fails (-1 on success). Written out, column by column
  // with independent updates: at these sizes a general library call costs
  // more than the arithmetic.
  int factorise_at(const Face<kMax>& face, T tau) {
    const int free_count = face.free_count;
    for (int b = 0; b < free_count; ++b) {
      for (int a = b; a < free_count; ++a) factor_(a, b) = H_(face.free[a], face.free[b]);
      factor_(b, b) += tau;
    }
    for (int j = 0; j < free_count; ++j) {
      if (!(factor_(j, j) > T(0))) return j;
      const T pivot = std::sqrt(factor_(j, j));
      factor_(j, j) = pivot;
      inverse_pivot_[j] = T(1) / pivot;  // divisions are slow: one per column
      for (int i = j + 1; i < free_count; ++i) factor_(i, j) *= inverse_pivot_[j];
      for (int k = j + 1; k < free_count; ++k) {
        const T l_kj = factor_(k, j);
        for (int i = k; i < free_count; ++i) factor_(i, k) -= factor_(i, j) * l_kj;
      }
    }
    return -1;
  }

  // After the factorisation failed at column j with pivot p <= 0: with A the
  // leading j + 1 block and v = [-A_j^-1 b; 1] (b its last column above the
  // diagonal), v.A v = p, so lambda_min <= p / |v|^2 and the shift must grow
  // by at least -p / |v|^2. A_j^-1 b = L_j^-T l, with l row j of L.
  T necessary_shift(int j) {
    T norm2 = T(1);
    for (int i = j - 1; i >= 0; --i) {
      T w = factor_(j, i);
      for (int k = i + 1; k < j; ++k) w -= factor_(k, i) * scratch_[k];
      scratch_[i] = w * inverse_pivot_[i];
      norm2 += scratch_[i] * scratch_[i];
    }
    return -factor_(j, j) / norm2;
  }

  Matrix<T, kMax> H_;
  Matrix<T, kMax> factor_;
  Vector<T, kMax> inverse_pivot_;
  Vector<T, kMax> scratch_;  // the shift's solve
};

}  // namespace hst::projected_newton
