// The step over the box: which bounds hold (the face), and where the free variables go.
//
// The minimiser's step d at u over the box l <= u + d <= up, on the
// quadratic model of a FaceSolver: which variables are held at a bound (the
// face) and where the free ones go. Two kinds of step:
// - the box minimiser, by a primal active-set loop started from Bertsekas'
//   epsilon-active set (the held variables go to their bounds, the free
//   ones towards the minimiser on that face; a free variable the move would
//   carry past its bound stops there and is held; on the face's minimiser,
//   the held variable whose multiplier has the wrong sign is released). Each
//   change lowers the model, so d is a descent direction, and the loop makes
//   at most 2n + 1 changes. Without it, a variable next to its bound whose
//   Newton step points outward is clipped every iteration while the others
//   move as if it were free, and the method crawls (docs/solvers.md).
// - the face step alone: the Newton step on the epsilon-active face, left to
//   the line search to project onto the box (Bertsekas 1982), which holds
//   every variable it carries past a bound at once. It is what the search
//   phase takes (minimiser.hpp) and what the loop returns when its
//   budget of face changes runs out.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "solvers/projected_newton/face_solver.hpp"

namespace hst::projected_newton {

// The bounds of the box, l <= u <= up.
template <typename T>
struct Box {
  const VectorOf<T>& lower;
  const VectorOf<T>& upper;
};

// What ActiveSetStep::find may do: take the face step alone, and how many
// face changes the box minimiser may make before the first face's step is
// taken instead.
struct StepRule {
  bool face_only = false;
  int max_face_changes = 0;
};

// A step found (d and H d are the ActiveSetStep's).
template <typename T>
struct BoxStep {
  // The multiple of the identity added to H: 0 when H_FF is positive
  // definite; chosen on the first face and kept, so that every face has
  // the same model.
  T tau = T(0);
  // The first face's step, for the search to project, rather than the
  // loop's point (the box minimiser, unless H_FF + tau I was not convex on
  // a released face or 2n + 1 changes ran out).
  bool face_step = false;
  int face_changes = 0;
  // The loop ended on the face of the solver's last factorisation, each
  // held variable's multiplier of the sign that holds it.
  bool on_factorised_face = false;

  bool regularised() const { return tau > T(0); }
  bool to_minimiser() const { return !face_step; }
};

template <typename T, int kMax>
class ActiveSetStep {
 public:
  explicit ActiveSetStep(int n) : n_(n), d_(n), Hd_(n), face_step_(n), rhs_(n), face_(n) {}

  // Bertsekas' epsilon-active set at u: within epsilon of a bound, with the
  // gradient pushing outward.
  void hold_epsilon_active(const Vector<T, kMax>& u, const Vector<T, kMax>& g, const Box<T>& box,
                           T epsilon) {
    for (int i = 0; i < n_; ++i) {
      const bool at_lower = u[i] <= box.lower[i] + epsilon && g[i] > T(0);
      const bool at_upper = u[i] >= box.upper[i] - epsilon && g[i] < T(0);
      face_.held[i] = at_lower || at_upper;
    }
  }

  // The step from the held set: the box minimiser, found within the rule's
  // face changes, else the first face's step; the face step alone when the
  // rule says so. Either only where H_FF needed no regularisation: else the
  // loop runs to the end. Afterwards Hd() = H d. None when no tau of the
  // safeguard makes H_FF + tau I positive definite.
  std::optional<BoxStep<T>> find(const Vector<T, kMax>& u, const Vector<T, kMax>& g,
                                 const Box<T>& box, FaceSolver<T, kMax>& solver,
                                 const StepRule& rule) {
    start_from_held(u, g, box);
    BoxStep<T> step;
    std::optional<T> tau;  // chosen on the first face with free variables
    for (int change = 0; change <= 2 * n_; ++change) {
      step.face_changes = change;
      // A regularised face step is no Newton step: the loop goes on.
      if (change > 0 && tau.value_or(T(0)) <= T(0) &&
          (rule.face_only || change == rule.max_face_changes)) {
        step.face_step = true;
        d_ = face_step_;
        Hd_is_current_ = false;
        break;
      }
      face_.list_free();
      if (face_.free_count > 0) {
        if (!tau) {
          tau = solver.regularise(face_);
          if (!tau) return std::nullopt;
        } else if (!solver.factorise(face_, *tau)) {
          break;  // a released face on which H + tau I is not convex: keep d
        }
        newton_step_on_face(g, *tau, solver);
        if (change == 0) {
          for (int a = 0; a < face_.free_count; ++a) face_step_[face_.free[a]] += rhs_[a];
        }
        if (move_to_blocking_bound(u, box)) continue;
      }
      update_Hd(solver);
      const int release = wrong_sign_multiplier(u, g, box, tau.value_or(T(0)));
      if (release < 0) {
        step.on_factorised_face = true;
        break;
      }
      face_.held[release] = 0;
    }
    update_Hd(solver);
    step.tau = tau.value_or(T(0));
    return step;
  }

  const Vector<T, kMax>& d() const { return d_; }
  const Vector<T, kMax>& Hd() const { return Hd_; }
  const Face<kMax>& face() const { return face_; }

 private:
  // d: the held variables at their bounds, the free ones where they are.
  void start_from_held(const Vector<T, kMax>& u, const Vector<T, kMax>& g, const Box<T>& box) {
    for (int i = 0; i < n_; ++i) {
      d_[i] = face_.held[i] ? (g[i] > T(0) ? box.lower[i] : box.upper[i]) - u[i] : T(0);
    }
    face_step_ = d_;
    Hd_is_current_ = d_.isZero(T(0));  // nothing held: H d = 0, no product needed
    if (Hd_is_current_) Hd_.setZero();
  }

  // rhs_ = the Newton step on the face from d, towards its minimiser d_F + p_F.
  void newton_step_on_face(const Vector<T, kMax>& g, T tau, FaceSolver<T, kMax>& solver) {
    update_Hd(solver);
    for (int a = 0; a < face_.free_count; ++a) {
      const int i = face_.free[a];
      rhs_[a] = -g[i] - Hd_[i] - tau * d_[i];
    }
    solver.solve(face_, rhs_);
  }

  // Moves d along the face step to its first blocking bound, or all the way.
  // Returns true when a bound blocked (and the face changed).
  bool move_to_blocking_bound(const Vector<T, kMax>& u, const Box<T>& box) {
    const int free_count = face_.free_count;
    T beta = T(1);
    int blocking = -1;
    for (int a = 0; a < free_count; ++a) {
      const T room = room_along_step(u, box, a);
      if (rhs_[a] != T(0) && room / rhs_[a] < beta) {
        beta = std::max(room / rhs_[a], T(0));
        blocking = a;
      }
    }
    if (blocking >= 0 && beta == T(0)) {
      // Free variables at a bound that the step would carry outward: all
      // are held at once, as d stays where it is (one factorisation for
      // all, not one each).
      for (int a = 0; a < free_count; ++a) {
        if (rhs_[a] != T(0) && room_along_step(u, box, a) / rhs_[a] <= T(0)) hold(u, box, a);
      }
      return true;
    }
    for (int a = 0; a < free_count; ++a) d_[face_.free[a]] += beta * rhs_[a];
    Hd_is_current_ = false;
    if (blocking < 0) return false;
    hold(u, box, blocking);
    return true;
  }

  // Hd_ = H d, unless it is already (a release leaves d where it was).
  void update_Hd(FaceSolver<T, kMax>& solver) {
    if (Hd_is_current_) return;
    solver.multiply(d_, Hd_);
    Hd_is_current_ = true;
  }

  // How far free variable a (in free order) can move in the direction of
  // the face step rhs_[a] before it meets its bound.
  T room_along_step(const Vector<T, kMax>& u, const Box<T>& box, int a) const {
    const int i = face_.free[a];
    return rhs_[a] < T(0) ? box.lower[i] - u[i] - d_[i] : box.upper[i] - u[i] - d_[i];
  }

  // Free variable a is held at the bound its face step points to.
  void hold(const Vector<T, kMax>& u, const Box<T>& box, int a) {
    const int i = face_.free[a];
    d_[i] = (rhs_[a] < T(0) ? box.lower[i] : box.upper[i]) - u[i];
    face_.held[i] = 1;
    Hd_is_current_ = false;
  }

  // The held variable whose model gradient points furthest into the box, or -1.
  int wrong_sign_multiplier(const Vector<T, kMax>& u, const Vector<T, kMax>& g, const Box<T>& box,
                            T tau) const {
    int release = -1;
    T worst = T(0);
    for (int i = 0; i < n_; ++i) {
      if (!face_.held[i]) continue;
      const T r = g[i] + Hd_[i] + tau * d_[i];
      const T into_box = u[i] + d_[i] <= box.lower[i] ? -r : r;
      if (into_box > worst) {
        worst = into_box;
        release = i;
      }
    }
    return release;
  }

  int n_;
  Vector<T, kMax> d_, Hd_;
  Vector<T, kMax> face_step_;  // the first face's Newton step, unclipped
  Vector<T, kMax> rhs_;        // the face step, in free order
  Face<kMax> face_;
  bool Hd_is_current_ = false;
};

}  // namespace hst::projected_newton
