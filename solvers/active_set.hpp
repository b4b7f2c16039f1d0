// projected_newton's step d at u over the box l <= u + d <= up, on the
// quadratic model of a FaceStep: which variables are held at a bound (the
// face) and where the free ones go. Two kinds of step:
// - the box minimiser, by a primal active-set loop started from Bertsekas'
//   epsilon-active set (the held variables go to their bounds, the free
//   ones towards the minimiser on that face; a free variable the move would
//   carry past its bound stops there and is held; on the face's minimiser,
//   the held variable whose multiplier has the wrong sign is released). Each
//   change lowers the model, so d is a descent direction, and the loop makes
//   at most 2n + 1 changes. Without it, a variable next to its bound whose
//   Newton step points outward is clipped every iteration while the others
//   move as if it were free, and the method crawls (250 iterations at the
//   p99 of closed-loop torque steps, 6 of 2400 at the 500 limit; now 15 and
//   none).
// - the face step alone: the Newton step on the epsilon-active face, left to
//   the line search to project onto the box (Bertsekas 1982), which holds
//   every variable it carries past a bound at once. It is what the search
//   phase takes (projected_newton.hpp) and what the loop returns when its
//   budget of face changes runs out.
#pragma once

#include <algorithm>
#include <cmath>

#include "solvers/face_step.hpp"

namespace hst {

template <int kMax>
class ActiveSetStep {
 public:
  using Vector = typename FaceStep<kMax>::Vector;
  using Indices = typename FaceStep<kMax>::Indices;

  struct Box {
    const Eigen::VectorXd& lower;
    const Eigen::VectorXd& upper;
  };

  explicit ActiveSetStep(int n)
      : n_(n), d_(n), Hd_(n), face_step_(n), rhs_(n), free_(n), held_(n) {}

  // Bertsekas' epsilon-active set at u: within epsilon of a bound, with the
  // gradient pushing outward.
  void hold_epsilon_active(const Vector& u, const Vector& g, const Box& box, double epsilon) {
    for (int i = 0; i < n_; ++i) {
      const bool at_lower = u[i] <= box.lower[i] + epsilon && g[i] > 0.0;
      const bool at_upper = u[i] >= box.upper[i] - epsilon && g[i] < 0.0;
      held_[i] = at_lower || at_upper;
    }
  }

  // The step from the held set: the box minimiser, found within
  // max_face_changes changes of the face, else the first face's step
  // (face_step_taken()); the face step alone when face_only. Either only
  // where H_FF needed no regularisation: else the loop runs to the end.
  // Returns tau, the multiple of the identity added to H (0 when H_FF is
  // positive definite; chosen on the first face and kept, so that every
  // face has the same model), with Hd() = H d; NaN when no tau of the
  // safeguard makes H_FF + tau I positive definite. Counts a regularised
  // step in safeguarded_steps.
  double find(const Vector& u, const Vector& g, const Box& box, FaceStep<kMax>& model,
              bool face_only, int max_face_changes, int& safeguarded_steps) {
    for (int i = 0; i < n_; ++i) {
      d_[i] = held_[i] ? (g[i] > 0.0 ? box.lower[i] : box.upper[i]) - u[i] : 0.0;
    }
    face_step_ = d_;
    Hd_is_current_ = d_.isZero(0.0);  // nothing held: H d = 0, no product needed
    if (Hd_is_current_) Hd_.setZero();
    face_step_taken_ = false;
    double tau = -1.0;  // not chosen yet
    for (int change = 0; change <= 2 * n_; ++change) {
      face_changes_ = change;
      // A regularised face step is no Newton step: the loop goes on.
      if (change > 0 && tau <= 0.0 && (face_only || change == max_face_changes)) {
        face_step_taken_ = true;
        d_ = face_step_;
        Hd_is_current_ = false;
        break;
      }
      const int free_count = list_free();
      if (free_count > 0) {
        if (tau < 0.0) {
          tau = model.regularise(held_, free_, free_count);
          if (std::isnan(tau)) return tau;
          if (tau > 0.0) ++safeguarded_steps;
        } else if (!model.factorise(held_, free_, free_count, tau)) {
          break;  // a released face on which H + tau I is not convex: keep d
        }
        newton_step_on_face(g, tau, model, free_count);
        if (change == 0) {
          for (int a = 0; a < free_count; ++a) face_step_[free_[a]] += rhs_[a];
        }
        if (move_to_blocking_bound(u, box, free_count)) continue;
      }
      update_Hd(model);
      const int release = wrong_sign_multiplier(u, g, box, tau);
      if (release < 0) break;
      held_[release] = 0;
    }
    update_Hd(model);
    return tau;
  }

  const Vector& d() const { return d_; }
  const Vector& Hd() const { return Hd_; }
  // Whether find() returned the first face's step, for the line search to
  // project, rather than the loop's point (the box minimiser, unless H_FF +
  // tau I was not convex on a released face or 2n + 1 changes ran out).
  bool face_step_taken() const { return face_step_taken_; }
  // The face changes find() made.
  int face_changes() const { return face_changes_; }

 private:
  int list_free() {
    int free_count = 0;
    for (int i = 0; i < n_; ++i) {
      if (!held_[i]) free_[free_count++] = i;
    }
    return free_count;
  }

  // rhs_ = the Newton step on the face from d, towards its minimiser d_F + p_F.
  void newton_step_on_face(const Vector& g, double tau, FaceStep<kMax>& model, int free_count) {
    update_Hd(model);
    for (int a = 0; a < free_count; ++a) {
      const int i = free_[a];
      rhs_[a] = -g[i] - Hd_[i] - tau * d_[i];
    }
    model.solve(free_, free_count, rhs_);
  }

  // Moves d along the face step to its first blocking bound, or all the way.
  // Returns true when a bound blocked (and the face changed).
  bool move_to_blocking_bound(const Vector& u, const Box& box, int free_count) {
    double beta = 1.0;
    int blocking = -1;
    for (int a = 0; a < free_count; ++a) {
      const double room = room_along_step(u, box, a);
      if (rhs_[a] != 0.0 && room / rhs_[a] < beta) {
        beta = std::max(room / rhs_[a], 0.0);
        blocking = a;
      }
    }
    if (blocking >= 0 && beta == 0.0) {
      // Free variables at a bound that the step would carry outward: all
      // are held at once, as d stays where it is (one factorisation for
      // all, not one each: 13 a warm iteration at N = 40).
      for (int a = 0; a < free_count; ++a) {
        if (rhs_[a] != 0.0 && room_along_step(u, box, a) / rhs_[a] <= 0.0) hold(u, box, a);
      }
      return true;
    }
    for (int a = 0; a < free_count; ++a) d_[free_[a]] += beta * rhs_[a];
    Hd_is_current_ = false;
    if (blocking < 0) return false;
    hold(u, box, blocking);
    return true;
  }

  // Hd_ = H d, unless it is already (a release leaves d where it was).
  void update_Hd(FaceStep<kMax>& model) {
    if (Hd_is_current_) return;
    model.multiply(d_, Hd_);
    Hd_is_current_ = true;
  }

  // How far free variable a (in free order) can move in the direction of
  // the face step rhs_[a] before it meets its bound.
  double room_along_step(const Vector& u, const Box& box, int a) const {
    const int i = free_[a];
    return rhs_[a] < 0.0 ? box.lower[i] - u[i] - d_[i] : box.upper[i] - u[i] - d_[i];
  }

  // Free variable a is held at the bound its face step points to.
  void hold(const Vector& u, const Box& box, int a) {
    const int i = free_[a];
    d_[i] = (rhs_[a] < 0.0 ? box.lower[i] : box.upper[i]) - u[i];
    held_[i] = 1;
    Hd_is_current_ = false;
  }

  // The held variable whose model gradient points furthest into the box, or -1.
  int wrong_sign_multiplier(const Vector& u, const Vector& g, const Box& box, double tau) const {
    int release = -1;
    double worst = 0.0;
    for (int i = 0; i < n_; ++i) {
      if (!held_[i]) continue;
      const double r = g[i] + Hd_[i] + std::max(tau, 0.0) * d_[i];
      const double into_box = u[i] + d_[i] <= box.lower[i] ? -r : r;
      if (into_box > worst) {
        worst = into_box;
        release = i;
      }
    }
    return release;
  }

  int n_;
  Vector d_, Hd_;
  Vector face_step_;  // the first face's Newton step, unclipped
  Vector rhs_;        // the face step, in free order
  Indices free_;      // the free variables, in order
  Indices held_;      // 1 where a variable is held at a bound (the face)
  bool Hd_is_current_ = false;
  bool face_step_taken_ = false;
  int face_changes_ = 0;
};

}  // namespace hst
