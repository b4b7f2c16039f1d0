#include "solvers/projected_newton.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace hst {
namespace {

using Clock = std::chrono::steady_clock;

// Inputs are of order one: a step below this changes them by a few ulps only.
constexpr double kRoundingStep = 8.0 * std::numeric_limits<double>::epsilon();
// The rounding floor of the projected gradient, in units of eps ||H||_F.
constexpr double kFloorFactor = 16.0;

// The iteration, on vectors and matrices of at most kMax entries per side:
// fixed-capacity storage for small horizons (no heap at all), dynamic storage
// allocated once before the loop otherwise.
template <int kMax>
class Iteration {
 public:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
  using Indices = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMax, 1>;

  // Storage for OCPs of this horizon, kept by the solver from one solve to
  // the next (the closed loop solves the same size again and again).
  Iteration(int horizon, const ProjectedNewtonOptions& options)
      : options_(options),
        n_(2 * horizon),
        workspace_(horizon),
        u_(n_),
        g_(n_),
        d_(n_),
        trial_(n_),
        free_(n_),
        held_(n_),
        reduced_(n_, n_),
        factor_(n_, n_),
        rhs_(n_),
        H_(n_, n_) {}

  int horizon() const { return workspace_.horizon(); }

  void run(const Ocp& ocp, Eigen::VectorXd& u, const SolveBudget& budget, Clock::time_point start,
           SolveResult& result) {
    ocp_ = &ocp;
    const Eigen::VectorXd& lower = ocp_->lower_bounds();
    const Eigen::VectorXd& upper = ocp_->upper_bounds();
    u_ = u;
    // Far from convergence every point needs a Hessian, so it is evaluated
    // with the gradient; close to it (projected gradient within 1e3 of the
    // target, where one quadratic-convergence step may finish) the gradient
    // alone is evaluated first, as it decides convergence. The floor test
    // uses the latest Hessian.
    double J = evaluate(result, true);
    bool hessian_current = true;
    double hessian_norm = H_.norm();
    const int max_iterations = std::min(options_.max_iterations, budget.max_iterations);
    // The gradient cannot be computed more exactly than about eps ||H||
    // (inputs are of order one): up to 1e-1 with the paper's torque weights.
    const auto rounding_floor = [&] {
      return kFloorFactor * std::numeric_limits<double>::epsilon() * hessian_norm;
    };
    const auto converged = [&](double pg) {
      if (pg <= options_.tolerance) return true;
      if (!(pg <= rounding_floor())) return false;
      // No numbers formatted here: that would cost more than an iteration.
      result.message = "converged to the rounding floor: projected gradient <= 16 eps ||H||_F";
      return true;
    };
    int stalled = 0;  // consecutive steps that decreased J only within rounding
    for (;;) {
      const double pg = ocp_->projected_gradient_norm(u_, g_);
      if (converged(pg)) {
        result.status = SolveStatus::kConverged;
        break;
      }
      if (!std::isfinite(J) || !g_.allFinite()) {
        result.status = SolveStatus::kNumericalError;
        result.message = "non-finite cost or gradient";
        break;
      }
      if (result.iterations >= max_iterations) {
        result.status = SolveStatus::kIterationLimit;
        break;
      }
      if (std::chrono::duration<double>(Clock::now() - start).count() > budget.max_wall_time_s) {
        result.status = SolveStatus::kTimeLimit;
        break;
      }
      if (!hessian_current) {
        add_hessian(result);
        hessian_norm = H_.norm();
      }
      if (!std::isfinite(hessian_norm)) {
        result.status = SolveStatus::kNumericalError;
        result.message = "non-finite Hessian";
        break;
      }
      if (converged(pg)) {
        result.status = SolveStatus::kConverged;
        break;
      }

      // Epsilon-active set: near a bound with the gradient pushing outward.
      const double epsilon = std::min(options_.active_set_epsilon, pg);
      int free_count = 0;
      for (int i = 0; i < n_; ++i) {
        const bool at_lower = u_[i] <= lower[i] + epsilon && g_[i] > 0.0;
        const bool at_upper = u_[i] >= upper[i] - epsilon && g_[i] < 0.0;
        held_[i] = at_lower || at_upper;
        if (!held_[i]) free_[free_count++] = i;
      }
      newton_direction(free_count, result);

      // A full step that no longer moves u beyond rounding cannot improve it.
      trial_ = (u_ + d_).cwiseMax(lower).cwiseMin(upper);
      if ((trial_ - u_).cwiseAbs().maxCoeff() <= kRoundingStep) {
        result.status = SolveStatus::kConverged;
        result.message =
            "converged to rounding: the Newton step is below 8 eps (projected "
            "gradient " +
            std::to_string(pg) + ")";
        break;
      }

      // Armijo search along the projection arc P(u + alpha d); the decrease
      // expected is alpha (-g_F . d_F) on the free variables plus g . (u - u(alpha))
      // on the active ones. Rounding in J is allowed for near the optimum.
      const double noise = 16.0 * std::numeric_limits<double>::epsilon() * std::abs(J);
      double free_slope = 0.0;
      for (int a = 0; a < free_count; ++a) free_slope -= g_[free_[a]] * d_[free_[a]];
      double alpha = 1.0, J_trial = J;
      bool accepted = false;
      for (int trial = 0; trial < 60; ++trial, alpha *= options_.backtracking) {
        trial_ = (u_ + alpha * d_).cwiseMax(lower).cwiseMin(upper);
        double expected = alpha * free_slope;
        for (int i = 0; i < n_; ++i) {
          if (held_[i]) expected += g_[i] * (u_[i] - trial_[i]);
        }
        J_trial = ocp_->cost(trial_);
        ++result.cost_evaluations;
        if (J - J_trial >= options_.armijo * expected - noise) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        result.status = SolveStatus::kNumericalError;
        result.message =
            "line search found no decrease (projected gradient " + std::to_string(pg) + ")";
        break;
      }
      // Accepted only within rounding in J, twice running: Newton steps no
      // longer find a decrease that double precision can show, so the point
      // is as good as this method gets (its projected gradient can stay above
      // the 16 eps ||H|| floor when H is badly conditioned).
      stalled = J - J_trial <= noise ? stalled + 1 : 0;
      u_ = trial_;
      ++result.iterations;
      if (stalled >= 2) {
        result.status = SolveStatus::kConverged;
        result.message = "converged to rounding: J no longer decreases beyond rounding";
        J = evaluate(result, false);
        break;
      }
      hessian_current = pg > 1e3 * std::max(options_.tolerance, rounding_floor());
      J = evaluate(result, hessian_current);
      if (hessian_current) hessian_norm = H_.norm();
    }
    u = u_;
  }

 private:
  // J and g at u, with H when asked for.
  double evaluate(SolveResult& result, bool with_hessian) {
    ++result.cost_evaluations;
    ++result.gradient_evaluations;
    if (!with_hessian) return ocp_->cost_gradient(u_, g_, workspace_);
    ++result.hessian_evaluations;
    return ocp_->cost_gradient_hessian(u_, g_, H_, workspace_);
  }

  // H at the point of the last evaluate() (J and g come out the same).
  void add_hessian(SolveResult& result) {
    ++result.hessian_evaluations;
    ocp_->cost_gradient_hessian(u_, g_, H_, workspace_);
  }

  // d_F = -(H_FF + tau I)^-1 g_F with the first tau of the sequence 0 (or
  // beta - min diagonal), then times 4, that makes the Cholesky factorisation
  // succeed (Nocedal and Wright, Alg. 3.3); d_A = -g_A / H_ii, a scaled
  // gradient step.
  void newton_direction(int free_count, SolveResult& result) {
    for (int i = 0; i < n_; ++i) {
      const double curvature = H_(i, i) > 0.0 ? H_(i, i) : 1.0;
      d_[i] = -g_[i] / curvature;
    }
    if (free_count == 0) return;
    for (int a = 0; a < free_count; ++a) {
      for (int b = 0; b < free_count; ++b) reduced_(a, b) = H_(free_[a], free_[b]);
    }
    auto reduced = reduced_.topLeftCorner(free_count, free_count);
    const double min_diagonal = reduced.diagonal().minCoeff();
    // A small start for tau: the diagonal spans decades here, and a tau of
    // 1e-3 of its largest entry would flatten the weakly curved directions.
    const double beta = std::max(1e-8 * reduced.diagonal().cwiseAbs().maxCoeff(), 1e-12);
    double tau = min_diagonal > 0.0 ? 0.0 : beta - min_diagonal;
    for (;;) {
      auto factor = factor_.topLeftCorner(free_count, free_count);
      factor = reduced;
      factor.diagonal().array() += tau;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(factor);
      if (llt.info() == Eigen::Success) {
        auto rhs = rhs_.head(free_count);
        for (int a = 0; a < free_count; ++a) rhs[a] = -g_[free_[a]];
        llt.solveInPlace(rhs);
        for (int a = 0; a < free_count; ++a) d_[free_[a]] = rhs[a];
        break;
      }
      tau = std::max(4.0 * tau, beta);
    }
    if (tau > 0.0) ++result.safeguarded_steps;
  }

  const Ocp* ocp_ = nullptr;
  const ProjectedNewtonOptions& options_;
  int n_;
  OcpWorkspace workspace_;
  Vector u_, g_, d_, trial_;
  Indices free_;  // the free variables, in order
  Indices held_;  // 1 where a variable is in the epsilon-active set
  Matrix reduced_, factor_;
  Vector rhs_;
  Matrix H_;
};

// Fixed capacity up to N = 10 (20 variables), the horizons of interest.
constexpr int kFixedCapacity = 20;

}  // namespace

struct ProjectedNewton::Storage {
  std::unique_ptr<Iteration<kFixedCapacity>> small;
  std::unique_ptr<Iteration<Eigen::Dynamic>> large;
};

ProjectedNewton::ProjectedNewton(ProjectedNewtonOptions options)
    : Solver("projected_newton"), options_(options), storage_(std::make_unique<Storage>()) {}

ProjectedNewton::~ProjectedNewton() = default;

template <typename Iteration>
Iteration& storage_for(std::unique_ptr<Iteration>& slot, int horizon,
                       const ProjectedNewtonOptions& options) {
  if (!slot || slot->horizon() != horizon) slot = std::make_unique<Iteration>(horizon, options);
  return *slot;
}

void ProjectedNewton::do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start,
                               const SolveBudget& budget, SolveResult& result) {
  const auto start = Clock::now();
  const bool warm = options_.initial_guess == InitialGuess::kWarmStart && warm_start != nullptr;
  result.u = ocp.project(warm ? *warm_start : Eigen::VectorXd::Zero(ocp.num_variables()));
  result.initial_guess = warm ? "warm_start" : "zeros";
  if (ocp.num_variables() <= kFixedCapacity) {
    storage_for(storage_->small, ocp.horizon(), options_).run(ocp, result.u, budget, start, result);
  } else {
    storage_for(storage_->large, ocp.horizon(), options_).run(ocp, result.u, budget, start, result);
  }
  if (result.message.empty()) {
    result.message = std::string(to_string(result.status)) + " after " +
                     std::to_string(result.iterations) + " iterations";
  }
}

std::unique_ptr<Solver> make_projected_newton(YamlMap& options) {
  ProjectedNewtonOptions o;
  o.tolerance = options.get_double("tolerance", o.tolerance);
  if (o.tolerance <= 0.0) options.fail("tolerance", "must be positive");
  o.max_iterations = options.get_int("max_iterations", o.max_iterations);
  if (o.max_iterations < 1) options.fail("max_iterations", "must be at least 1");
  o.armijo = options.get_double("armijo", o.armijo);
  if (o.armijo <= 0.0 || o.armijo >= 0.5) options.fail("armijo", "must lie in (0, 0.5)");
  o.backtracking = options.get_double("backtracking", o.backtracking);
  if (o.backtracking <= 0.0 || o.backtracking >= 1.0) {
    options.fail("backtracking", "must lie in (0, 1)");
  }
  o.active_set_epsilon = options.get_double("active_set_epsilon", o.active_set_epsilon);
  if (o.active_set_epsilon < 0.0) options.fail("active_set_epsilon", "must not be negative");
  o.initial_guess = options.get_enum("initial_guess", kInitialGuessNames, o.initial_guess);
  return std::make_unique<ProjectedNewton>(o);
}

}  // namespace hst
