#include "solvers/convergence_check.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace hst {
namespace {

// |J| as the scale of J, never zero.
template <typename T>
T cost_scale(T cost) {
  return std::max(std::abs(cost), std::numeric_limits<T>::min());
}

// Searches P(u + 2^-k direction) for a lower J; true when one refutes the claim.
template <typename T>
bool search_arc(const BasicOcp<T>& ocp, const VectorOf<T>& u, const VectorOf<T>& direction, T cost,
                BasicVerificationResult<T>& result) {
  T best = cost - result.relative_decrease * cost_scale(cost);
  for (int k = 0; k < kVerificationSteps; ++k) {
    const VectorOf<T> trial = ocp.project(u + std::ldexp(T(1), -k) * direction);
    const T J = ocp.cost(trial);
    ++result.cost_evaluations;
    if (J < best) {
      best = J;
      result.best_point = trial;
    }
    result.relative_decrease = (cost - best) / cost_scale(cost);
    if (!result.verified()) return true;
  }
  return false;
}

// The Newton step on the variables not held at a bound (held: at the bound,
// to 1e-10 of the box, with the gradient pushing outward), on the reduced
// Hessian with its eigenvalues made positive (each at least 1e-12 of the
// largest), so that the step is a descent direction wherever H is not
// positive definite. Nothing without free variables; `non_finite` set when
// the derivatives at u are not finite (nothing can then be verified).
template <typename T>
std::optional<VectorOf<T>> newton_direction(const BasicOcp<T>& ocp, const VectorOf<T>& u,
                                            bool& non_finite) {
  using Vector = VectorOf<T>;
  using Matrix = MatrixOf<T>;
  Vector g;
  Matrix H;
  ocp.cost_gradient_hessian(u, g, H);
  non_finite = !H.allFinite() || !g.allFinite();
  if (non_finite) return std::nullopt;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const T margin = T(1e-10) * (ocp.upper_bounds()[i] - ocp.lower_bounds()[i]);
    const bool held = (u[i] <= ocp.lower_bounds()[i] + margin && g[i] > 0) ||
                      (u[i] >= ocp.upper_bounds()[i] - margin && g[i] < 0);
    if (!held) free.push_back(i);
  }
  if (free.empty()) return std::nullopt;
  const auto n = static_cast<Eigen::Index>(free.size());
  Matrix H_free(n, n);
  Vector g_free(n);
  for (Eigen::Index a = 0; a < n; ++a) {
    g_free[a] = g[free[a]];
    for (Eigen::Index b = 0; b < n; ++b) H_free(a, b) = H(free[a], free[b]);
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(H_free);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  const Vector& lambda = eigen.eigenvalues();
  const T floor = T(1e-12) * lambda.cwiseAbs().maxCoeff();
  if (!(floor > 0)) return std::nullopt;
  const Vector inverse = lambda.cwiseAbs().cwiseMax(floor).cwiseInverse();
  const Vector step =
      -eigen.eigenvectors() * (inverse.asDiagonal() * (eigen.eigenvectors().transpose() * g_free));
  Vector d = Vector::Zero(u.size());
  for (Eigen::Index a = 0; a < n; ++a) d[free[a]] = step[a];
  if (!d.allFinite()) return std::nullopt;
  return d;
}

}  // namespace

template <typename T>
T stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u, const VectorOf<T>& gradient, T cost) {
  const T scale = cost_scale(cost);
  T largest = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const T step =
        std::clamp(u[i] - gradient[i] / scale, ocp.lower_bounds()[i], ocp.upper_bounds()[i]) - u[i];
    largest = std::max(largest, std::abs(step));
  }
  return largest;
}

template <typename T>
BasicVerificationResult<T> verify_stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u,
                                               const VectorOf<T>& gradient, T cost, T threshold) {
  BasicVerificationResult<T> result;
  result.best_point = u;
  result.threshold = threshold;
  // Fail closed: a claim at a point where J or its derivatives are not
  // finite is never verified.
  const auto refuted = [&]() {
    result.relative_decrease = std::numeric_limits<T>::infinity();
    return result;
  };
  if (!std::isfinite(cost) || !u.allFinite() || !gradient.allFinite() ||
      gradient.size() != u.size()) {
    return refuted();
  }
  const T largest_gradient = gradient.cwiseAbs().maxCoeff();
  if (largest_gradient > 0 &&
      search_arc(ocp, u, VectorOf<T>(-gradient / largest_gradient), cost, result)) {
    return result;
  }
  bool non_finite = false;
  if (const auto d = newton_direction(ocp, u, non_finite)) search_arc(ocp, u, *d, cost, result);
  if (non_finite) return refuted();
  return result;
}

template double stationarity(const Ocp&, const VectorOf<double>&, const VectorOf<double>&, double);
template float stationarity(const BasicOcp<float>&, const VectorOf<float>&, const VectorOf<float>&,
                            float);
template VerificationResult verify_stationarity(const Ocp&, const VectorOf<double>&,
                                                const VectorOf<double>&, double, double);
template BasicVerificationResult<float> verify_stationarity(const BasicOcp<float>&,
                                                            const VectorOf<float>&,
                                                            const VectorOf<float>&, float, float);

}  // namespace hst
