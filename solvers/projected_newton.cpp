#include "solvers/projected_newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/config_error.hpp"
#include "solvers/active_set.hpp"
#include "solvers/arc_search.hpp"
#include "solvers/convergence_check.hpp"
#include "solvers/face_step.hpp"

namespace hst {
namespace {

// Inputs are of order one: a step below this changes them by a few ulps only.
constexpr double kRoundingStep = 8.0 * std::numeric_limits<double>::epsilon();
// A decrease the Newton model predicts below this fraction of |J| is no
// decrease: three orders below what the framework's check refutes.
constexpr double kNegligibleDecrease = 1e-12;
// The search phase (projected_newton.hpp) starts when the active-set loop
// needs more face changes than this, and ends after a step that changes the
// bound status of at most kSearchEndsAt variables (docs/solvers.md).
// A face step the search cuts below kShortFaceStep ends the phase for the
// solve: the face's model misleads there (the exact Hessian on torque
// steps, far from the optimum), and steps lost in rounding would follow.
constexpr int kFaceChangesBeforeSearch = 6;
constexpr int kSearchEndsAt = 3;
constexpr double kShortFaceStep = 0.1;
// Hybrid (projected_newton.hpp): near the optimum (the model predicts a
// decrease below kNearOptimum |J|), a step to the model's minimiser longer
// than kSlowContraction of the one before is linear convergence, and the
// exact Hessian takes over (docs/solvers.md, "The worst case").
constexpr double kSlowContraction = 0.5;
constexpr double kNearOptimum = 1e-3;

// The iteration: the model and its face steps (face_step.hpp), the step
// over the box (active_set.hpp) and the search along it (arc_search.hpp),
// on storage for OCPs of one horizon, kept by the solver from one solve to
// the next (the closed loop solves the same size again and again).
template <int kMax>
class Iteration {
 public:
  using Vector = typename FaceStep<kMax>::Vector;

  Iteration(int horizon, bool structured, const ProjectedNewtonOptions& options)
      : options_(options),
        n_(2 * horizon),
        model_(horizon, structured),
        active_set_(n_),
        arc_(n_, options.armijo, options.backtracking),
        u_(n_),
        g_(n_) {}

  int horizon() const { return model_.horizon(); }
  bool structured() const { return model_.structured(); }

  void run(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
    ocp_ = &ocp;
    u_ = request.initial;
    kind_ = initial_hessian(ocp);
    J_ = evaluate(u_, true, result);
    hessian_at_u_ = true;  // else H is from the previous point, a short step away
    previous_local_step_ = std::numeric_limits<double>::infinity();
    face_steps_failed_ = false;
    searching_ = options_.search_phase == SearchPhase::kAlways;
    arc_.restart();
    while (!stop(request, result)) {
      if (!step(result)) break;
    }
    result.u = u_;
  }

 private:
  // The tests before a step: converged on the projected gradient, a
  // non-finite model, the budget. True to stop, with the status set.
  bool stop(const SolveRequest& request, SolveResult& result) {
    pg_ = ocp_->projected_gradient_norm(u_, g_);
    if (pg_ <= options_.tolerance) {
      result.status = SolveStatus::kConverged;
    } else if (!std::isfinite(J_) || !g_.allFinite() || !model_.is_finite()) {
      result.status = SolveStatus::kNumericalError;
      result.message = "non-finite cost or derivatives";
    } else if (result.iterations >= request.max_iterations) {
      result.status = SolveStatus::kIterationLimit;
    } else if (request.past_deadline()) {
      result.status = SolveStatus::kTimeLimit;
    } else {
      return false;
    }
    return true;
  }

  // One step: the direction over the box, then the search along its
  // projection arc. False to stop (the status is set).
  bool step(SolveResult& result) {
    const Box box{ocp_->lower_bounds(), ocp_->upper_bounds()};
    active_set_.hold_epsilon_active(u_, g_, box, std::min(options_.active_set_epsilon, pg_));
    const int budget = searching_ || !search_allowed() ? 2 * n_ + 1 : kFaceChangesBeforeSearch;
    const double tau =
        active_set_.find(u_, g_, box, model_, searching_, budget, result.safeguarded_steps);
    if (std::isnan(tau)) {
      result.status = SolveStatus::kNumericalError;
      result.message = "the Hessian could not be made positive definite (overflow)";
      return false;
    }
    const Vector& d = active_set_.d();
    const bool to_minimiser = !active_set_.face_step_taken();
    searching_ = !to_minimiser;
    const bool regularised = tau > 0.0;
    // The decrease the quadratic model predicts for the full step.
    const double predicted = -g_.dot(d) - 0.5 * d.dot(active_set_.Hd());
    if (to_minimiser && !regularised && predicted <= kNegligibleDecrease * std::abs(J_)) {
      result.status = SolveStatus::kConverged;
      result.message = "converged: the Newton model predicts a decrease below 1e-12 |J|";
      return false;
    }
    // A full step that no longer moves u beyond rounding cannot improve it.
    const double step_size = arc_.full_step(*ocp_, u_, d);
    if (step_size <= kRoundingStep) return !stop_if_verified(result);

    const bool chord_next = arc_.chord_next(regularised, to_minimiser, step_size);
    const auto evaluate_full = [&](const Vector& at) { return evaluate(at, !chord_next, result); };
    if (!arc_.search(*ocp_, J_, u_, g_, d, evaluate_full, result.cost_evaluations)) {
      // The face step, or the previous point's H, misled: try again with H
      // at u; else the check decides (the first trial overwrote g and H).
      const bool retry = searching_ || !hessian_at_u_;
      if (searching_) face_steps_failed_ = true;
      searching_ = false;
      J_ = evaluate(u_, true, result);
      hessian_at_u_ = true;
      return retry || !stop_if_verified(result);
    }
    if (searching_ && arc_.alpha() < kShortFaceStep) face_steps_failed_ = true;
    const bool stalled = arc_.stalled_after_step(J_, step_size, hessian_at_u_);
    const bool watched =
        options_.hessian == NewtonHessian::kHybrid && kind_ == HessianKind::kGaussNewton;
    const bool local = watched && to_minimiser && !regularised &&
                       predicted <= kNearOptimum * std::abs(J_) &&
                       bounds_changed(arc_.point()) == 0;
    accept(chord_next, watched && switch_if_slow(local, step_size), result);
    return !stalled || !stop_if_verified(result);
  }

  // The Hessian a solve starts with: hybrid starts with Gauss-Newton where J
  // is a sum of squares.
  HessianKind initial_hessian(const Ocp& ocp) const {
    if (options_.hessian == NewtonHessian::kExact) return HessianKind::kExact;
    if (options_.hessian == NewtonHessian::kGaussNewton || ocp.is_sum_of_squares()) {
      return HessianKind::kGaussNewton;
    }
    return HessianKind::kExact;
  }

  // Hybrid, while on Gauss-Newton: the exact Hessian from the accepted
  // point on, once two local steps in a row (to the model's minimiser,
  // unregularised, near the optimum, changing no bound) contract by less
  // than kSlowContraction: linear convergence. True when it switched.
  bool switch_if_slow(bool local, double step_size) {
    const bool slow = local && step_size > kSlowContraction * previous_local_step_;
    previous_local_step_ = local ? step_size : std::numeric_limits<double>::infinity();
    if (slow) kind_ = HessianKind::kExact;
    return slow;
  }

  // Moves to the search's point; ends the search phase after a step that
  // changed few bounds.
  void accept(bool chord_next, bool new_hessian, SolveResult& result) {
    if (searching_ && bounds_changed(arc_.point()) <= kSearchEndsAt) searching_ = false;
    u_ = arc_.point();
    ++result.iterations;
    if (arc_.alpha() == 1.0 && !new_hessian) {
      J_ = arc_.cost();
      hessian_at_u_ = !chord_next;
    } else {
      J_ = evaluate(u_, true, result);
      hessian_at_u_ = true;
    }
  }

  // The search phase: `auto` where it was measured to pay (docs/solvers.md),
  // on the Riccati step (a face change is an O(N) refactorisation) with the
  // Gauss-Newton Hessian (the exact one's face steps mislead far from the
  // optimum); given up for the solve once a face step found no decrease or
  // a short one.
  bool search_allowed() const {
    if (face_steps_failed_) return false;
    return options_.search_phase == SearchPhase::kAlways ||
           (options_.search_phase == SearchPhase::kAuto && model_.structured() &&
            kind_ == HessianKind::kGaussNewton);
  }

  // The variables that reach or leave a bound between u and `to`.
  int bounds_changed(const Vector& to) const {
    const Eigen::VectorXd& lower = ocp_->lower_bounds();
    const Eigen::VectorXd& upper = ocp_->upper_bounds();
    int changed = 0;
    for (int i = 0; i < n_; ++i) {
      const bool before = u_[i] == lower[i] || u_[i] == upper[i];
      const bool after = to[i] == lower[i] || to[i] == upper[i];
      changed += before != after;
    }
    return changed;
  }

  // Where rounding stops the Newton iteration (a step too short to move u,
  // a line search that finds nothing, decreases within rounding) while the
  // model still predicts a decrease, the framework's own check
  // (convergence_check.hpp) decides: converged if it finds no lower point,
  // else the iteration goes on from the point it found. Returns true to stop.
  bool stop_if_verified(SolveResult& result) {
    const VerificationResult check =
        verify_stationarity(*ocp_, Eigen::VectorXd(u_), Eigen::VectorXd(g_), J_);
    result.cost_evaluations += check.cost_evaluations;
    if (check.verified()) {
      result.status = SolveStatus::kConverged;
      result.message =
          "converged: no step along the gradient or Newton arc lowers J beyond "
          "1e-9 |J|";
      return true;
    }
    u_ = check.best_point;
    J_ = evaluate(u_, true, result);
    hessian_at_u_ = true;
    arc_.restart();
    return false;
  }

  // J and g at `at` into g_, with the model's Hessian when asked for.
  double evaluate(const Vector& at, bool with_hessian, SolveResult& result) {
    ++result.cost_evaluations;
    ++result.gradient_evaluations;
    if (with_hessian) ++result.hessian_evaluations;
    return model_.evaluate(*ocp_, at, g_, with_hessian, kind_);
  }

  using Box = typename ActiveSetStep<kMax>::Box;

  const Ocp* ocp_ = nullptr;
  const ProjectedNewtonOptions& options_;
  int n_;
  FaceStep<kMax> model_;
  ActiveSetStep<kMax> active_set_;
  ArcSearch<kMax> arc_;
  Vector u_, g_;
  double J_ = 0.0, pg_ = 0.0;
  bool hessian_at_u_ = true;
  HessianKind kind_ = HessianKind::kGaussNewton;  // of the model now
  double previous_local_step_ = 0.0;  // the full step of the last local one, else infinity
  bool searching_ = false;            // in the search phase: face steps, projected
  bool face_steps_failed_ = false;
};

// Fixed capacity up to N = 10 (20 variables), the horizons of interest.
constexpr int kFixedCapacity = 20;

}  // namespace

struct ProjectedNewton::Storage {
  std::unique_ptr<Iteration<kFixedCapacity>> small;
  std::unique_ptr<Iteration<Eigen::Dynamic>> large;
};

void ProjectedNewtonOptions::validate() const {
  if (!(tolerance > 0.0)) throw ConfigError("tolerance", "must be positive");
  if (max_iterations < 1) throw ConfigError("max_iterations", "must be at least 1");
  if (!(armijo > 0.0 && armijo < 0.5)) throw ConfigError("armijo", "must lie in (0, 0.5)");
  if (!(backtracking > 0.0 && backtracking < 1.0)) {
    throw ConfigError("backtracking", "must lie in (0, 1)");
  }
  if (!(active_set_epsilon >= 0.0)) {
    throw ConfigError("active_set_epsilon", "must not be negative");
  }
}

ProjectedNewton::ProjectedNewton(const ProjectedNewtonOptions& options)
    : Solver("projected_newton", options.initial_guess, options.max_iterations),
      options_(options),
      storage_(std::make_unique<Storage>()) {
  options_.validate();
}

ProjectedNewton::~ProjectedNewton() = default;

template <typename Iteration>
Iteration& storage_for(std::unique_ptr<Iteration>& slot, int horizon, bool structured,
                       const ProjectedNewtonOptions& options) {
  if (!slot || slot->horizon() != horizon || slot->structured() != structured) {
    slot = std::make_unique<Iteration>(horizon, structured, options);
  }
  return *slot;
}

void ProjectedNewton::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  if (options_.hessian == NewtonHessian::kGaussNewton && !ocp.is_sum_of_squares()) {
    // The problem, not the program, is at fault: a status (Solver::solve).
    throw std::runtime_error(
        "the Gauss-Newton Hessian needs weights that are not negative (hessian: exact does not)");
  }
  const bool small = ocp.num_variables() <= kFixedCapacity;
  const bool structured =
      options_.step == NewtonStep::kRiccati || (options_.step == NewtonStep::kAuto && !small);
  if (small) {
    storage_for(storage_->small, ocp.horizon(), structured, options_).run(ocp, request, result);
  } else {
    storage_for(storage_->large, ocp.horizon(), structured, options_).run(ocp, request, result);
  }
  if (result.message.empty()) {
    result.message = std::string(to_string(result.status)) + " after " +
                     std::to_string(result.iterations) + " iterations";
  }
}

}  // namespace hst
