// The search along the projection arc, with the chord and stall rules.
//
// The minimiser's globalisation: an Armijo backtracking search along the
// projection arc P(u + alpha d) (Bertsekas 1982), the chord rule that lets
// a short step keep the previous point's Hessian, and the stall rule that
// hands a point where the working precision shows no decrease to the framework's
// check. The decrease asked for is armijo times the first-order decrease
// g.(u - P(u + alpha d)), which is alpha g.(-d) while u + alpha d stays in
// the box (the box minimiser's steps, for alpha <= 1) and stays positive
// when the projection bends the arc (the search phase's face steps).
#pragma once

#include <cmath>
#include <limits>

#include "core/ocp.hpp"
#include "solvers/projected_newton/evaluator.hpp"
#include "solvers/projected_newton/face_solver.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
class ArcSearch {
 public:
  // A full step this short (largest change in u) leaves H for the next step.
  static constexpr T kChordStep = T(1e-3);
  static constexpr int kMaxBacktracks = 60;

  ArcSearch(int n, T armijo, T backtracking)
      : armijo_(armijo), backtracking_(backtracking), trial_(n) {}

  // Forgets the step history: a new start, or a point the check moved to.
  void restart() {
    stalled_ = 0;
    previous_step_ = std::numeric_limits<T>::infinity();
  }

  // Sets the trial point to the full step P(u + d) and returns its size,
  // the largest change in u.
  T full_step(const BasicOcp<T>& ocp, const Vector<T, kMax>& u, const Vector<T, kMax>& d) {
    trial_ = (u + d).cwiseMax(ocp.lower_bounds()).cwiseMin(ocp.upper_bounds());
    return (trial_ - u).cwiseAbs().maxCoeff();
  }

  // After a short, contracting, unregularised full step to the model's
  // minimiser H has barely changed, and the next step reuses it (a chord
  // step, whose rate is the relative change of H, about the step size):
  // that saves two thirds of an evaluation.
  bool chord_next(bool regularised, bool to_minimiser, T step_size) const {
    return to_minimiser && !regularised && step_size <= kChordStep &&
           step_size <= T(0.1) * previous_step_;
  }

  // Backtracks from the full step set by full_step() until J falls by the
  // Armijo fraction of the first-order decrease, rounding in J allowed for.
  // The full step, accepted nearly always, is evaluated by evaluate_full
  // (with the derivatives the next iteration needs: one evaluation then
  // gives them and J), the shorter ones by J alone. False when no step of
  // kMaxBacktracks halvings is accepted.
  template <typename EvaluateFull>
  bool search(Evaluator<T, kMax>& evaluator, T J, const Vector<T, kMax>& u,
              const Vector<T, kMax>& g, const Vector<T, kMax>& d, EvaluateFull&& evaluate_full) {
    const BasicOcp<T>& ocp = evaluator.ocp();
    const T noise = T(16) * std::numeric_limits<T>::epsilon() * std::abs(J);
    alpha_ = T(1);
    for (int trial = 0; trial < kMaxBacktracks; ++trial, alpha_ *= backtracking_) {
      if (trial == 0) {
        cost_ = evaluate_full(trial_);
      } else {
        trial_ = (u + alpha_ * d).cwiseMax(ocp.lower_bounds()).cwiseMin(ocp.upper_bounds());
        cost_ = evaluator.cost(trial_);
      }
      if (J - cost_ >= armijo_ * g.dot(u - trial_) - noise) return true;
    }
    return false;
  }

  T alpha() const { return alpha_; }
  T cost() const { return cost_; }
  const Vector<T, kMax>& point() const { return trial_; }

  // Books an accepted step of `step_size` from a point of cost J. Returns
  // true when it, and the one before, decreased J only within rounding with
  // H from their own points: Newton steps no longer find a decrease that
  // the working precision can show, so the point is as good as this method gets
  // (its projected gradient can stay above the 16 eps ||H|| floor when H is
  // badly conditioned).
  bool stalled_after_step(T J, T step_size, bool hessian_at_u) {
    const T noise = T(16) * std::numeric_limits<T>::epsilon() * std::abs(J);
    stalled_ = J - cost_ <= noise && hessian_at_u ? stalled_ + 1 : 0;
    previous_step_ = step_size;
    return stalled_ >= 2;
  }

 private:
  T armijo_, backtracking_;
  Vector<T, kMax> trial_;
  T alpha_ = T(1), cost_ = T(0);
  int stalled_ = 0;  // consecutive steps that decreased J only within rounding
  T previous_step_ = std::numeric_limits<T>::infinity();
};

}  // namespace hst::projected_newton
