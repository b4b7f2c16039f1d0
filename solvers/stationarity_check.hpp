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
    if constexpr (kMax != Eigen::Dynamic) {
      H_free_.resize(n, n);
      g_free_.resize(n);
      scratch_.resize(n);
      reduce(n, H_free_);
      eigen_.compute(H_free_);
      if (eigen_.info() != Eigen::Success) return false;
      return step_on_free(n, eigen_.eigenvalues(), eigen_.eigenvectors());
    } else {
      // Contiguous n x n at the start of the storage: Eigen's QR step takes
      // the eigenvectors' data with a leading dimension of n.
      Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>> vectors(vectors_.data(), n, n);
      reduce(n, vectors);
      auto values = values_.head(n);
      if (!decompose_in_place(vectors, values)) return false;
      return step_on_free(n, values, vectors);
    }
  }

  // The reduced Hessian's lower triangle and the reduced gradient, on the
  // first n free variables.
  template <typename Block>
  void reduce(int n, Block&& h) {
    for (int a = 0; a < n; ++a) {
      g_free_[a] = g_[free_[a]];
      for (int b = 0; b <= a; ++b) h(a, b) = H_(free_[a], free_[b]);
    }
  }

  // The Newton step on the free variables from the eigenpairs of their
  // reduced Hessian. Products into storage of their own: nothing allocated.
  template <typename Values, typename Vectors>
  bool step_on_free(int n, const Values& lambda, const Vectors& vectors) {
    const T floor = T(1e-12) * lambda.cwiseAbs().maxCoeff();
    if (!(floor > 0)) return false;
    auto g = g_free_.head(n);
    auto scratch = scratch_.head(n);
    scratch.noalias() = vectors.transpose() * g;
    g = lambda.cwiseAbs().cwiseMax(floor).cwiseInverse().cwiseProduct(scratch);
    scratch.noalias() = vectors * g;
    direction_.setZero();
    for (int a = 0; a < n; ++a) direction_[free_[a]] = -scratch[a];
    return direction_.allFinite();
  }

  // With dynamic storage, the steps of Eigen's SelfAdjointEigenSolver::
  // compute (scale, tridiagonalise, form Q, QR on the tridiagonal matrix)
  // on a block of storage sized once: compute() on a matrix of another size
  // would allocate it again, and the workspace of forming Q at every call.
  // `vectors` holds the lower triangle in, the eigenvectors out.
  template <typename Vectors, typename Values>
  bool decompose_in_place(Vectors& vectors, Values& values) {
    const Eigen::Index n = vectors.rows();
    vectors.template triangularView<Eigen::StrictlyUpper>().setZero();
    T scale = vectors.cwiseAbs().maxCoeff();
    if (scale == T(0)) scale = T(1);
    vectors /= scale;
    auto householder = householder_.head(std::max<Eigen::Index>(n - 1, 0));
    auto subdiagonal = subdiagonal_.head(std::max<Eigen::Index>(n - 1, 0));
    if (n > 1) Eigen::internal::tridiagonalization_inplace(vectors, householder);
    values = vectors.diagonal();
    subdiagonal = vectors.template diagonal<-1>();
    auto workspace = householder_workspace_.head(n);
    Eigen::HouseholderSequence<Vectors, decltype(householder)>(vectors, householder)
        .setLength(n - 1)
        .setShift(1)
        .evalTo(vectors, workspace);
    const Eigen::ComputationInfo info = Eigen::internal::computeFromTridiagonal_impl(
        values, subdiagonal, kEigenIterations, true, vectors);
    values *= scale;
    return info == Eigen::Success;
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
