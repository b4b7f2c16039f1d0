// The verification of convergence_check.hpp as storage sized once: for a
// solver that checks its own stops in its iteration loop (projected_newton
// in single precision) without allocating, with at most kMax variables
// (Eigen::Dynamic: any). verify_stationarity() runs it on fresh storage.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/ocp.hpp"

namespace hst {

inline constexpr double kVerifiedDecrease = 1e-9;
inline constexpr int kVerificationSteps = 41;

// |J| as the scale of J, never zero.
template <typename T>
T cost_scale(T cost) {
  return std::max(std::abs(cost), std::numeric_limits<T>::min());
}

template <typename T>
struct CheckOutcome {
  // (J(u) - min J along the arc) / |J(u)|, >= 0; infinite when J, u, the
  // gradient or the Hessian at u is not finite (never verified).
  T relative_decrease = 0;
  int cost_evaluations = 0;
  T threshold = T(kVerifiedDecrease);  // the claim stands up to this decrease
  bool verified() const { return relative_decrease <= threshold; }
};

template <typename T, int kMax = Eigen::Dynamic>
class StationarityCheck {
 public:
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;

  explicit StationarityCheck(int horizon)
      : n_(2 * horizon),
        workspace_(horizon),
        trial_(n_),
        best_(n_),
        direction_(n_),
        g_(n_),
        g_free_(n_),
        scratch_(n_),
        H_(n_, n_),
        H_free_(n_, n_),
        eigen_(kMax == Eigen::Dynamic ? 0 : n_),
        vectors_(n_, n_),
        values_(n_),
        subdiagonal_(std::max(n_ - 1, 1)),
        householder_(std::max(n_ - 1, 1)),
        householder_workspace_(n_),
        free_(n_) {}

  // `gradient` and `cost` are J's at u. Stops at the first point that
  // refutes the claim; evaluates the Hessian once when the gradient arc
  // finds none. `threshold` is kVerifiedDecrease, or a precision's own.
  template <typename U, typename G>
  CheckOutcome<T> verify(const BasicOcp<T>& ocp, const U& u, const G& gradient, T cost,
                         T threshold) {
    CheckOutcome<T> outcome;
    outcome.threshold = threshold;
    best_ = u;
    // Fail closed: a claim where J or its derivatives are not finite is
    // never verified.
    if (!std::isfinite(cost) || !u.allFinite() || !gradient.allFinite() ||
        gradient.size() != u.size() || u.size() != n_) {
      outcome.relative_decrease = std::numeric_limits<T>::infinity();
      return outcome;
    }
    const T largest_gradient = gradient.cwiseAbs().maxCoeff();
    if (largest_gradient > 0) {
      direction_ = -gradient / largest_gradient;
      if (search_arc(ocp, u, cost, outcome)) return outcome;
    }
    bool non_finite = false;
    if (newton_direction(ocp, u, non_finite)) search_arc(ocp, u, cost, outcome);
    if (non_finite) outcome.relative_decrease = std::numeric_limits<T>::infinity();
    return outcome;
  }

  // The point of the decrease found (u if none).
  const Vector& best_point() const { return best_; }

 private:
  // Searches P(u + 2^-k direction) for a lower J; true when one refutes the
  // claim. Once a step rounds to u itself, so do the shorter ones: the arc
  // ends there (in float from k = 25 or so, in double hardly ever).
  template <typename U>
  bool search_arc(const BasicOcp<T>& ocp, const U& u, T cost, CheckOutcome<T>& outcome) {
    T best = cost - outcome.relative_decrease * cost_scale(cost);
    for (int k = 0; k < kVerificationSteps; ++k) {
      trial_ = (u + std::ldexp(T(1), -k) * direction_)
                   .cwiseMax(ocp.lower_bounds())
                   .cwiseMin(ocp.upper_bounds());
      if (trial_ == u) return false;
      const T J = ocp.cost(trial_);
      ++outcome.cost_evaluations;
      if (J < best) {
        best = J;
        best_ = trial_;
      }
      outcome.relative_decrease = (cost - best) / cost_scale(cost);
      if (!outcome.verified()) return true;
    }
    return false;
  }

  // The Newton step on the variables not held at a bound (held: at the
  // bound, to 1e-10 of the box, with the gradient pushing outward), on the
  // reduced Hessian with its eigenvalues made positive (each at least 1e-12
  // of the largest), so that the step is a descent direction wherever H is
  // not positive definite. False without free variables; `non_finite` set
  // when the derivatives at u are not finite (nothing can then be verified).
  template <typename U>
  bool newton_direction(const BasicOcp<T>& ocp, const U& u, bool& non_finite) {
    ocp.cost_gradient_hessian(u, g_, H_, workspace_);
    non_finite = !H_.allFinite() || !g_.allFinite();
    if (non_finite) return false;
    int n = 0;
    for (int i = 0; i < n_; ++i) {
      const T margin = T(1e-10) * (ocp.upper_bounds()[i] - ocp.lower_bounds()[i]);
      const bool held = (u[i] <= ocp.lower_bounds()[i] + margin && g_[i] > 0) ||
                        (u[i] >= ocp.upper_bounds()[i] - margin && g_[i] < 0);
      if (!held) free_[n++] = i;
    }
    if (n == 0) return false;
    reduce(n);
    if (!decompose()) return false;
    const auto& lambda = eigenvalues();
    const T floor = T(1e-12) * lambda.cwiseAbs().maxCoeff();
    if (!(floor > 0)) return false;
    // Products into storage of their own: no temporary is allocated.
    scratch_.noalias() = eigenvectors().transpose() * g_free_;
    g_free_ = lambda.cwiseAbs().cwiseMax(floor).cwiseInverse().cwiseProduct(scratch_);
    scratch_.noalias() = eigenvectors() * g_free_;
    g_free_ = -scratch_;
    direction_.setZero();
    for (int a = 0; a < n; ++a) direction_[free_[a]] = g_free_[a];
    return direction_.allFinite();
  }

  // H and g on the first n free variables. With fixed capacity the reduced
  // matrix is resized to n; with dynamic storage that would allocate, so it
  // keeps its size and the rest is decoupled: zero gradient, zero coupling,
  // and a diagonal no larger in magnitude than H's largest eigenvalue (the
  // floor below is unchanged). The direction on the free variables is the
  // same.
  void reduce(int n) {
    if constexpr (kMax != Eigen::Dynamic) {
      H_free_.resize(n, n);
      g_free_.resize(n);
      scratch_.resize(n);
    } else {
      H_free_.setZero();
      g_free_.setZero();
    }
    T diagonal = 0;
    for (int a = 0; a < n; ++a) {
      g_free_[a] = g_[free_[a]];
      for (int b = 0; b < n; ++b) H_free_(a, b) = H_(free_[a], free_[b]);
      diagonal = std::max(diagonal, std::abs(H_free_(a, a)));
    }
    for (int a = n; a < H_free_.rows(); ++a) H_free_(a, a) = diagonal;
  }

  // H_free_'s eigenvalues and eigenvectors. With dynamic storage, the steps
  // of Eigen's SelfAdjointEigenSolver::compute (scale, tridiagonalise, form
  // Q, QR on the tridiagonal matrix), with the workspace of forming Q kept
  // here: compute() allocates it at each call.
  bool decompose() {
    if constexpr (kMax != Eigen::Dynamic) {
      eigen_.compute(H_free_);
      return eigen_.info() == Eigen::Success;
    } else {
      vectors_ = H_free_.template triangularView<Eigen::Lower>();
      T scale = vectors_.cwiseAbs().maxCoeff();
      if (scale == T(0)) scale = T(1);
      vectors_.template triangularView<Eigen::Lower>() /= scale;
      Eigen::internal::tridiagonalization_inplace(vectors_, householder_);
      values_ = vectors_.diagonal();
      subdiagonal_ = vectors_.template diagonal<-1>();
      Eigen::HouseholderSequence<Matrix, Vector>(vectors_, householder_)
          .setLength(n_ - 1)
          .setShift(1)
          .evalTo(vectors_, householder_workspace_);
      const Eigen::ComputationInfo info = Eigen::internal::computeFromTridiagonal_impl(
          values_, subdiagonal_, kEigenIterations, true, vectors_);
      values_ *= scale;
      return info == Eigen::Success;
    }
  }
  const Vector& eigenvalues() const {
    if constexpr (kMax != Eigen::Dynamic)
      return eigen_.eigenvalues();
    else
      return values_;
  }
  const Matrix& eigenvectors() const {
    if constexpr (kMax != Eigen::Dynamic)
      return eigen_.eigenvectors();
    else
      return vectors_;
  }
  static constexpr int kEigenIterations = 30;  // SelfAdjointEigenSolver's, per eigenvalue

  int n_;
  BasicOcpWorkspace<T> workspace_;
  Vector trial_, best_, direction_, g_, g_free_, scratch_;
  Matrix H_, H_free_;
  Eigen::SelfAdjointEigenSolver<Matrix> eigen_;  // with fixed capacity
  Matrix vectors_;                               // with dynamic storage: the decomposition's
  Vector values_, subdiagonal_, householder_, householder_workspace_;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMax, 1> free_;
};

}  // namespace hst
