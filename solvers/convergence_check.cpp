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
double cost_scale(double cost) { return std::max(std::abs(cost), DBL_MIN); }

// Searches P(u + 2^-k direction) for a lower J; true when one refutes the claim.
bool search_arc(const Ocp& ocp, const Eigen::VectorXd& u, const Eigen::VectorXd& direction,
                double cost, VerificationResult& result) {
  double best = cost - result.relative_decrease * cost_scale(cost);
  for (int k = 0; k < kVerificationSteps; ++k) {
    const Eigen::VectorXd trial = ocp.project(u + std::ldexp(1.0, -k) * direction);
    const double J = ocp.cost(trial);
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
std::optional<Eigen::VectorXd> newton_direction(const Ocp& ocp, const Eigen::VectorXd& u,
                                                bool& non_finite) {
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  ocp.cost_gradient_hessian(u, g, H);
  non_finite = !H.allFinite() || !g.allFinite();
  if (non_finite) return std::nullopt;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double margin = 1e-10 * (ocp.upper_bounds()[i] - ocp.lower_bounds()[i]);
    const bool held = (u[i] <= ocp.lower_bounds()[i] + margin && g[i] > 0.0) ||
                      (u[i] >= ocp.upper_bounds()[i] - margin && g[i] < 0.0);
    if (!held) free.push_back(i);
  }
  if (free.empty()) return std::nullopt;
  const auto n = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd H_free(n, n);
  Eigen::VectorXd g_free(n);
  for (Eigen::Index a = 0; a < n; ++a) {
    g_free[a] = g[free[a]];
    for (Eigen::Index b = 0; b < n; ++b) H_free(a, b) = H(free[a], free[b]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H_free);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd& lambda = eigen.eigenvalues();
  const double floor = 1e-12 * lambda.cwiseAbs().maxCoeff();
  if (!(floor > 0.0)) return std::nullopt;
  const Eigen::VectorXd inverse = lambda.cwiseAbs().cwiseMax(floor).cwiseInverse();
  const Eigen::VectorXd step =
      -eigen.eigenvectors() * (inverse.asDiagonal() * (eigen.eigenvectors().transpose() * g_free));
  Eigen::VectorXd d = Eigen::VectorXd::Zero(u.size());
  for (Eigen::Index a = 0; a < n; ++a) d[free[a]] = step[a];
  if (!d.allFinite()) return std::nullopt;
  return d;
}

}  // namespace

double stationarity(const Ocp& ocp, const Eigen::VectorXd& u, const Eigen::VectorXd& gradient,
                    double cost) {
  const double scale = cost_scale(cost);
  double largest = 0.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double step =
        std::clamp(u[i] - gradient[i] / scale, ocp.lower_bounds()[i], ocp.upper_bounds()[i]) - u[i];
    largest = std::max(largest, std::abs(step));
  }
  return largest;
}

VerificationResult verify_stationarity(const Ocp& ocp, const Eigen::VectorXd& u,
                                       const Eigen::VectorXd& gradient, double cost) {
  VerificationResult result;
  result.best_point = u;
  // Fail closed: a claim at a point where J or its derivatives are not
  // finite is never verified.
  const auto refuted = [&]() {
    result.relative_decrease = std::numeric_limits<double>::infinity();
    return result;
  };
  if (!std::isfinite(cost) || !u.allFinite() || !gradient.allFinite() ||
      gradient.size() != u.size()) {
    return refuted();
  }
  const double largest_gradient = gradient.cwiseAbs().maxCoeff();
  if (largest_gradient > 0.0 && search_arc(ocp, u, -gradient / largest_gradient, cost, result)) {
    return result;
  }
  bool non_finite = false;
  if (const auto d = newton_direction(ocp, u, non_finite)) search_arc(ocp, u, *d, cost, result);
  if (non_finite) return refuted();
  return result;
}

}  // namespace hst
