// A Riccati face bordered by bounds held since its factorisation.
//
// The face of a Riccati factorisation with variables held since, without
// factorising again: the Newton system on the smaller face is the factored
// one bordered by the new bounds, [A E; E^T 0] [x; lambda] = [r; 0], and is
// solved through its Schur complement C = E^T A^-1 E (the active-set
// updates of Gill, Murray, Saunders and Wright, as qpOASES makes them).
// A face change at stage k factorises stages k, .., 0 again; one column
// A^-1 e_i of the border is one solve, about a fifth of a factorisation.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>

#include "solvers/projected_newton/face_solver.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
class FaceBorder {
 public:
  // Variables held beyond the factored face; more, and it is factorised.
  static constexpr int kMaxSize = 8;

  explicit FaceBorder(int n) : columns_(n, kMaxSize), column_(n) {}

  int size() const { return size_; }
  void clear() { size_ = 0; }

  // Makes the border that of `held`, where held is the factored face
  // (factored_held) with variables added, at most kMaxSize of them and at
  // most max_new not in the border yet, none of the factored face's
  // released. solve(v) solves in place with the factors. False, the border
  // cleared, where held is no such face.
  template <typename Solve>
  bool extend_to(const Indices<kMax>& held, const Indices<kMax>& factored_held, int max_new,
                 Solve&& solve) {
    int kept = 0;  // the border's variables still held keep their columns
    for (int b = 0; b < size_; ++b) {
      if (!held[variables_[b]]) continue;
      variables_[kept] = variables_[b];
      if (kept != b) columns_.col(kept) = columns_.col(b);
      ++kept;
    }
    size_ = kept;
    const int n = static_cast<int>(held.size());
    int added = 0;
    for (int i = 0; i < n; ++i) {
      if (held[i] == factored_held[i] || contains(i)) continue;
      if (factored_held[i] || ++added > max_new || size_ + added > kMaxSize) return fail();
    }
    for (int i = 0; i < n; ++i) {
      if (held[i] == factored_held[i] || contains(i)) continue;
      column_.setZero();
      column_[i] = T(1);
      solve(column_);
      columns_.col(size_) = column_;
      variables_[size_++] = i;
    }
    if (size_ == 0) return true;
    Schur C(size_, size_);
    for (int a = 0; a < size_; ++a) {
      for (int b = 0; b < size_; ++b) C(a, b) = columns_(variables_[a], b);
    }
    schur_.compute(C);
    return schur_.info() == Eigen::Success || fail();
  }

  // x <- x - W C^-1 E^T x, W = A^-1 E: the factored face's solution of
  // A x = r made the bordered face's (zero at the border's variables).
  void correct(Vector<T, kMax>& x) const {
    if (size_ == 0) return;
    Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMaxSize, 1> lambda(size_);
    for (int a = 0; a < size_; ++a) lambda[a] = x[variables_[a]];
    schur_.solveInPlace(lambda);
    x.noalias() -= columns_.leftCols(size_) * lambda;
    for (int a = 0; a < size_; ++a) x[variables_[a]] = T(0);
  }

 private:
  using Schur = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSize, kMaxSize>;

  bool contains(int i) const {
    for (int b = 0; b < size_; ++b) {
      if (variables_[b] == i) return true;
    }
    return false;
  }

  bool fail() {
    size_ = 0;
    return false;
  }

  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMaxSize> columns_;  // W
  Vector<T, kMax> column_;
  std::array<int, kMaxSize> variables_{};  // E's columns
  int size_ = 0;
  Eigen::LLT<Schur> schur_;
};

}  // namespace hst::projected_newton
