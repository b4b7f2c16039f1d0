// The search phase's state: when face steps replace box minimisers.
//
// The search phase's state (minimiser.hpp): for starts far from the
// optimum's active set, the step is the Newton step on the epsilon-active
// face, projected onto the box by the search, which finds many active
// bounds at once (Bertsekas' projected Newton step), instead of the box
// minimiser, whose face changes each cost a refactorisation
// (docs/solvers.md).
#pragma once

#include "core/ocp.hpp"
#include "solvers/projected_newton/options.hpp"

namespace hst::projected_newton {

template <typename T>
class SearchPhaseState {
 public:
  // The phase starts when the box minimiser needs more face changes than
  // this, and ends after a step that changes the bound status of at most
  // kEndsAt variables. A face step the search cuts below kShortFaceStep
  // gives the phase up for the solve: the face's model misleads there (the
  // exact Hessian on torque steps, far from the optimum), and steps lost in
  // rounding would follow.
  static constexpr int kFaceChangesBefore = 6;
  static constexpr int kEndsAt = 3;
  static constexpr T kShortFaceStep = T(0.1);

  SearchPhaseState(SearchPhase option, bool structured)
      : option_(option), structured_(structured) {}

  void start() {
    active_ = option_ == SearchPhase::kAlways;
    given_up_ = false;
  }

  // Whether the next step is the face step alone.
  bool active() const { return active_; }

  // The face changes the box minimiser may make among n variables.
  int face_change_budget(int n, HessianKind kind) const {
    return active_ || !allowed(kind) ? 2 * n + 1 : kFaceChangesBefore;
  }

  // The phase is on exactly while face steps are taken.
  void after_box_step(bool face_step) { active_ = face_step; }

  // No step along the arc decreased J: the phase is given up. True when it
  // was on (the step is worth a retry from the box minimiser).
  bool after_failed_search() {
    const bool was_active = active_;
    if (active_) given_up_ = true;
    active_ = false;
    return was_active;
  }

  // An accepted step of length alpha along the arc that changed the bound
  // status of `bounds_changed()` variables (evaluated only while on).
  template <typename BoundsChanged>
  void after_accepted_step(T alpha, BoundsChanged&& bounds_changed) {
    if (!active_) return;
    if (alpha < kShortFaceStep) given_up_ = true;
    if (bounds_changed() <= kEndsAt) active_ = false;
  }

 private:
  // `auto` where it was measured to pay (docs/solvers.md): on the Riccati
  // step (a face change is an O(N) refactorisation) with the Gauss-Newton
  // Hessian (the exact one's face steps mislead far from the optimum).
  bool allowed(HessianKind kind) const {
    if (given_up_) return false;
    return option_ == SearchPhase::kAlways ||
           (option_ == SearchPhase::kAuto && structured_ && kind == HessianKind::kGaussNewton);
  }

  SearchPhase option_;
  bool structured_;
  bool active_ = false;
  bool given_up_ = false;
};

}  // namespace hst::projected_newton
