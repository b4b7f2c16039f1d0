// The projected Newton iteration: evaluate, pick the face, step, search, accept, test.
//
// Bertsekas 1982. At N = 5 the full 2N x 2N Hessian that the paper avoided is
// a 10 x 10 matrix, cheap to factorise; on long horizons the step on each
// face is a Riccati recursion over the Hessian's stage form instead (as HPIPM
// does for SQP), O(N) per face.
//
// Each iteration evaluates J, g and the model's Hessian (hessian_schedule.hpp),
// picks the face (the epsilon-active set: variables within eps of a bound
// with the gradient pushing outward), takes the Newton step on the quadratic
// model over the box from that face (active_set_step.hpp; a multiple of the
// identity added where the reduced Hessian is not positive definite,
// counted in safeguarded_steps), searches along the projection arc
// P(u + alpha d) (arc_search.hpp), accepts the point and tests. Converged
// when the projected-gradient norm is at most `tolerance`, when the Newton
// model predicts a decrease below 1e-12 |J| (in float: 8 ulps, where the
// model's rounding is bounded, model_certifies), or, where rounding stops
// the iteration, when the framework's check (convergence_check.hpp) finds
// no lower point. For starts far from the optimum's active set, the search
// phase (search_phase.hpp) takes face steps instead of box minimisers.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>

#include "solvers/precision.hpp"
#include "solvers/projected_newton/active_set_step.hpp"
#include "solvers/projected_newton/arc_search.hpp"
#include "solvers/projected_newton/dense_face_solver.hpp"
#include "solvers/projected_newton/evaluator.hpp"
#include "solvers/projected_newton/hessian_schedule.hpp"
#include "solvers/projected_newton/options.hpp"
#include "solvers/projected_newton/riccati_face_solver.hpp"
#include "solvers/projected_newton/search_phase.hpp"
#include "solvers/solver.hpp"
#include "solvers/stationarity_check.hpp"

namespace hst::projected_newton {

// Fixed capacity up to N = 10 (20 variables), the horizons of interest.
inline constexpr int kFixedCapacity = 20;

// The face solver is chosen once, here: `structured` picks the Riccati one.
// Storage is for OCPs of one horizon, kept by the solver from one solve to
// the next (the closed loop solves the same size again and again).
template <typename T, int kMax>
class Minimiser {
 public:
  Minimiser(int horizon, bool structured, const ProjectedNewtonOptions& options)
      : options_(options),
        tolerance_(T(options.tolerance)),
        active_set_epsilon_(T(options.active_set_epsilon)),
        n_(2 * horizon),
        structured_(structured),
        evaluator_(horizon),
        face_solver_(make_face_solver(horizon, structured)),
        active_set_(n_),
        arc_(n_, options.armijo, options.backtracking),
        hessian_(options.hessian),
        search_phase_(options.search_phase, structured),
        check_(horizon),
        u_(n_),
        g_(n_) {}

  int horizon() const { return n_ / 2; }
  bool structured() const { return structured_; }

  void run(const BasicOcp<T>& ocp, const SolveRequest& request, SolveResult& result) {
    start(ocp, request, result);
    request.mark_iteration();
    while (!stops_before_step(request, result)) {
      const bool goes_on = iterate(result);
      request.mark_iteration();  // each iteration's end, the last one's too
      if (!goes_on) break;
    }
    result.u = u_.template cast<double>();
  }

 private:
  static std::unique_ptr<FaceSolver<T, kMax>> make_face_solver(int horizon, bool structured) {
    if (structured) return std::make_unique<RiccatiFaceSolver<T, kMax>>(horizon);
    return std::make_unique<DenseFaceSolver<T, kMax>>(2 * horizon);
  }

  void start(const BasicOcp<T>& ocp, const SolveRequest& request, SolveResult& result) {
    evaluator_.start(ocp, result);
    u_ = request.initial.template cast<T>();
    hessian_.start(ocp);
    search_phase_.start();
    arc_.restart();
    evaluate_model();
  }

  // One iteration after the tests: pick the face, take the step over the
  // box, search along its arc, accept the point. False to stop (the status
  // is set).
  bool iterate(SolveResult& result) {
    const std::optional<BoxStep<T>> step = take_box_step();
    if (!step) return !hessian_overflowed(result);
    if (step->regularised()) ++result.safeguarded_steps;
    const T predicted = predicted_decrease();
    if (model_predicts_no_decrease(*step, predicted)) {
      // In single precision the model can be wrong by more than its
      // prediction (a Hessian of 1e10 condition factorised in float): it
      // is trusted where its conditioning bounds that error, else the
      // check decides.
      if (kTrustsTheModel || model_certifies(*step)) {
        return !converged_on_the_model(result);
      }
      return !stop_if_verified(result);
    }
    // A full step that no longer moves u beyond rounding cannot improve it.
    const T step_size = arc_.full_step(ocp(), u_, active_set_.d());
    if (step_size <= kRoundingStep) return !stop_if_verified(result);

    const bool chord_next = arc_.chord_next(step->regularised(), step->to_minimiser(), step_size);
    if (!search(chord_next)) return !after_failed_search(result);
    search_phase_.after_accepted_step(arc_.alpha(), [&] { return bounds_changed(); });
    const bool stalled = arc_.stalled_after_step(J_, step_size, hessian_at_u_);
    const bool switched = hessian_.switch_if_slow(is_local(*step, predicted), step_size);
    accept(chord_next, switched, result);
    return !stalled || !stop_if_verified(result);
  }

  // The face (the epsilon-active set) and the step from it.
  std::optional<BoxStep<T>> take_box_step() {
    const Box<T> box{ocp().lower_bounds(), ocp().upper_bounds()};
    active_set_.hold_epsilon_active(u_, g_, box, std::min(active_set_epsilon_, pg_));
    const StepRule rule{search_phase_.active(),
                        search_phase_.face_change_budget(n_, hessian_.kind())};
    std::optional<BoxStep<T>> step = active_set_.find(u_, g_, box, *face_solver_, rule);
    if (step) search_phase_.after_box_step(step->face_step);
    return step;
  }

  // The decrease the quadratic model predicts for the full step.
  T predicted_decrease() const {
    const Vector<T, kMax>& d = active_set_.d();
    return -g_.dot(d) - T(0.5) * d.dot(active_set_.Hd());
  }

  // Along the arc from the full step, which is evaluated with H unless the
  // next step is a chord step.
  bool search(bool chord_next) {
    const auto evaluate_full = [&](const Vector<T, kMax>& at) {
      return chord_next ? evaluator_.cost_gradient(at, g_)
                        : face_solver_->evaluate_model(evaluator_, at, g_, hessian_.kind());
    };
    return arc_.search(evaluator_, J_, u_, g_, active_set_.d(), evaluate_full);
  }

  // A step to the model's minimiser, unregularised, near the optimum and
  // changing no bound (hessian_schedule.hpp).
  bool is_local(const BoxStep<T>& step, T predicted) const {
    return hessian_.watching() && step.to_minimiser() && !step.regularised() &&
           predicted <= HessianSchedule<T>::kNearOptimum * std::abs(J_) && bounds_changed() == 0;
  }

  // Moves to the search's point, with J and H there (H kept for a chord
  // step; evaluated again after a shortened step or a new Hessian kind).
  void accept(bool chord_next, bool new_hessian, SolveResult& result) {
    u_ = arc_.point();
    ++result.iterations;
    if (arc_.alpha() == T(1) && !new_hessian) {
      J_ = arc_.cost();
      hessian_at_u_ = !chord_next;
    } else {
      evaluate_model();
    }
  }

  // The tests before a step. True to stop, with the status set.
  bool stops_before_step(const SolveRequest& request, SolveResult& result) {
    pg_ = ocp().projected_gradient_norm(u_, g_);
    return converged_on_the_gradient(result) || not_finite(result) ||
           at_the_iteration_limit(request, result) || past_the_deadline(request, result);
  }

  bool converged_on_the_gradient(SolveResult& result) const {
    if (!(pg_ <= tolerance_)) return false;
    result.status = SolveStatus::kConverged;
    return true;
  }

  bool not_finite(SolveResult& result) const {
    if (std::isfinite(J_) && g_.allFinite() && face_solver_->is_finite()) return false;
    result.status = SolveStatus::kNumericalError;
    result.message = "non-finite cost or derivatives";
    return true;
  }

  static bool at_the_iteration_limit(const SolveRequest& request, SolveResult& result) {
    if (result.iterations < request.max_iterations) return false;
    result.status = SolveStatus::kIterationLimit;
    return true;
  }

  static bool past_the_deadline(const SolveRequest& request, SolveResult& result) {
    if (!request.past_deadline()) return false;
    result.status = SolveStatus::kTimeLimit;
    return true;
  }

  // The tests after the step is found. True to stop.
  static bool hessian_overflowed(SolveResult& result) {
    result.status = SolveStatus::kNumericalError;
    result.message = "the Hessian could not be made positive definite (overflow)";
    return true;
  }

  bool model_predicts_no_decrease(const BoxStep<T>& step, T predicted) const {
    return step.to_minimiser() && !step.regularised() &&
           predicted <= kNegligibleDecrease * std::abs(J_);
  }

  static bool converged_on_the_model(SolveResult& result) {
    result.status = SolveStatus::kConverged;
    result.message = kTrustsTheModel
                         ? "converged: the Newton model predicts a decrease below 1e-12 |J|"
                         : "converged: the Newton model, its rounding bounded, predicts a "
                           "decrease below 32 float ulps of |J|";
    return true;
  }

  // The certificate of a stop in T where the model predicts no decrease,
  // from what the step already has: the box minimiser of the model on the
  // face last factorised, unregularised, every held multiplier of the
  // right sign. The computed step d is then exact for H_FF + E with
  // |E_ij| <= gamma_(3n+1) sqrt(h_ii h_jj) (Higham, Thm. 10.4), and where
  // n gamma_(3n+1) / lambda_min(S H_FF S) <= 1/3 (S scales H_FF to a unit
  // diagonal) the exact Newton decrease is at most 4 times the computed
  // one, itself below 8 ulps of |J|: under the check's 64. The Riccati
  // step (long horizons, lambda_min 1e-10) is left to the check.
  bool model_certifies(const BoxStep<T>& step) {
    if (!step.on_factorised_face) return false;
    const int n = active_set_.face().free_count;
    const T gamma = gamma_n(3 * n + 1);
    return T(n) * gamma * face_solver_->scaled_inverse_bound(active_set_.face()) <= T(1) / T(3);
  }

  // Higham's gamma_k = k u / (1 - k u), u the unit roundoff.
  static T gamma_n(int k) {
    const T ku = T(k) * PrecisionTraits<T>::epsilon / T(2);
    return ku / (T(1) - ku);
  }

  // No step along the arc decreased J: the face step, or the previous
  // point's H, misled, and the step is tried again with H at u; else the
  // check decides (the first trial overwrote g and H). True to stop.
  bool after_failed_search(SolveResult& result) {
    const bool retry = search_phase_.after_failed_search() || !hessian_at_u_;
    evaluate_model();
    return !retry && stop_if_verified(result);
  }

  // Where rounding stops the Newton iteration (a step too short to move u,
  // a line search that finds nothing, decreases within rounding) while the
  // model still predicts a decrease, the framework's own check
  // (convergence_check.hpp) decides: converged if it finds no lower point,
  // else the iteration goes on from the point it found. True to stop.
  bool stop_if_verified(SolveResult& result) {
    const CheckOutcome<T> check = check_.verify(ocp(), u_, g_, J_, kCheckThreshold);
    evaluator_.add_cost_evaluations(check.cost_evaluations);
    if (check.verified()) {
      result.status = SolveStatus::kConverged;
      result.message = kTrustsTheModel
                           ? "converged: no step along the gradient or Newton arc lowers J "
                             "beyond 1e-9 |J|"
                           : "converged: no step along the gradient or Newton arc lowers J "
                             "beyond 64 float ulps of |J|";
      return true;
    }
    u_ = check_.best_point();
    ++result.iterations;  // a move, and what bounds a run of them
    evaluate_model();
    arc_.restart();
    return false;
  }

  // J, g and the model's H at u.
  void evaluate_model() {
    J_ = face_solver_->evaluate_model(evaluator_, u_, g_, hessian_.kind());
    hessian_at_u_ = true;
  }

  // The variables that reach or leave a bound between u and the search's point.
  int bounds_changed() const {
    const Vector<T, kMax>& to = arc_.point();
    const VectorOf<T>& lower = ocp().lower_bounds();
    const VectorOf<T>& upper = ocp().upper_bounds();
    int changed = 0;
    for (int i = 0; i < n_; ++i) {
      const bool before = u_[i] == lower[i] || u_[i] == upper[i];
      const bool after = to[i] == lower[i] || to[i] == upper[i];
      changed += before != after;
    }
    return changed;
  }

  const BasicOcp<T>& ocp() const { return evaluator_.ocp(); }

  // Whether a stop on the model's prediction alone is sound (see iterate()).
  static constexpr bool kTrustsTheModel = std::is_same_v<T, double>;
  // Inputs are of order one: a step below this changes them by a few ulps only.
  static constexpr T kRoundingStep = 8 * std::numeric_limits<T>::epsilon();
  // A decrease the Newton model predicts below this fraction of |J| is no
  // decrease: three orders below what the framework's check refutes (in
  // single precision, 8 and 64 ulps of J: precision.hpp).
  static constexpr T kNegligibleDecrease = PrecisionTraits<T>::relative_decrease(1e-12, 8);
  static constexpr T kCheckThreshold =
      PrecisionTraits<T>::relative_decrease(kVerifiedDecrease, kVerifiedDecreaseUlps);

  const ProjectedNewtonOptions& options_;
  T tolerance_, active_set_epsilon_;  // the options in T
  int n_;
  bool structured_;
  Evaluator<T, kMax> evaluator_;
  std::unique_ptr<FaceSolver<T, kMax>> face_solver_;
  ActiveSetStep<T, kMax> active_set_;
  ArcSearch<T, kMax> arc_;
  HessianSchedule<T> hessian_;
  SearchPhaseState<T> search_phase_;
  StationarityCheck<T, kMax> check_;  // the framework's check, on storage of its own
  Vector<T, kMax> u_, g_;
  T J_ = 0, pg_ = 0;
  bool hessian_at_u_ = true;  // else H is from the previous point, a short step away
};

}  // namespace hst::projected_newton
