// The face step by a Riccati recursion over the stages, for long horizons.
//
// On the Hessian's stage form (stage_form.hpp), O(N), no 2N x 2N matrix
// formed. Variables held since the last factorisation are a border
// (face_border.hpp) where that costs less than factorising again.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/projected_newton/evaluator.hpp"
#include "solvers/projected_newton/face_border.hpp"
#include "solvers/projected_newton/face_solver.hpp"
#include "solvers/projected_newton/stage_form.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
class RiccatiFaceSolver final : public FaceSolver<T, kMax> {
 public:
  explicit RiccatiFaceSolver(int horizon)
      : scratch_(2 * horizon),
        factorised_held_(2 * horizon),
        border_(2 * horizon),
        stages_(horizon),
        rate_stages_(horizon) {}

  int horizon() const { return stages_.horizon(); }
  // The variables held beyond the factors' face, by the border.
  int bordered() const { return border_.size(); }

  T evaluate_model(Evaluator<T, kMax>& evaluator, const Vector<T, kMax>& u, Vector<T, kMax>& g,
                   HessianKind kind) override {
    rate_ = evaluator.ocp().has_input_rate();
    factorised_tau_ = -T(1);  // a new stage form
    border_.clear();
    if (kind == HessianKind::kGaussNewton && !rate_) {
      const T J = evaluator.stage_factors(u, g);
      stages_.load_gauss_newton(evaluator.workspace());
      return J;
    }
    const T J = evaluator.stage_hessians(u, g, kind);
    on_stages([&](auto& stages) { stages.load(evaluator.ocp(), evaluator.workspace()); });
    return J;
  }

  bool is_finite() const override { return rate_ ? rate_stages_.is_finite() : stages_.is_finite(); }

  void multiply(const Vector<T, kMax>& v, Vector<T, kMax>& out) override {
    on_stages([&](auto& stages) { stages.multiply(v, out); });
  }

  // 0, then from 1e-8 of the largest pivot seen, times 4 until every
  // stage's Q_FF is positive definite.
  std::optional<T> regularise(const Face<kMax>& face) override {
    T tau = T(0);
    for (int tries = 0; factorise_stages(face.held, tau) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nullopt;
      tau = std::max(T(4) * tau, std::max(T(1e-8) * largest_pivot_, T(1e-12)));
    }
    return tau;
  }

  // On the factors' face with a few more variables held, a border to them,
  // where that costs less than factorising again.
  bool factorise(const Face<kMax>& face, T tau) override {
    // A stage's factorisation costs about 4.5 of its solves (660 and 145
    // instructions): a border column, one solve, is worth it while the
    // columns cost less than the stages to factorise again.
    const int columns_worth = 4 * (last_changed_stage(face.held) + 1) / horizon();
    if (tau == factorised_tau_ && columns_worth > 0 &&
        border_.extend_to(face.held, factorised_held_, columns_worth,
                          [&](Vector<T, kMax>& v) { factored_solve(v); })) {
      return true;
    }
    return factorise_stages(face.held, tau) < 0;
  }

  void solve(const Face<kMax>& face, Vector<T, kMax>& rhs) override {
    scratch_.setZero();
    for (int a = 0; a < face.free_count; ++a) scratch_[face.free[a]] = rhs[a];
    factored_solve(scratch_);
    border_.correct(scratch_);
    for (int a = 0; a < face.free_count; ++a) rhs[a] = scratch_[face.free[a]];
  }

  // None: bounding it would take the stages' inverses, which the
  // recursion exists to avoid.
  T scaled_inverse_bound(const Face<kMax>&) override { return std::numeric_limits<T>::infinity(); }

 private:
  // The stage form in use: with the previous input in the stage state when
  // the input-rate term is on (stage_form.hpp).
  template <typename F>
  decltype(auto) on_stages(F&& f) {
    return rate_ ? f(rate_stages_) : f(stages_);
  }

  // With the same stage form and tau as the last factorisation, only the
  // last stage whose held inputs changed and the stages before it are
  // factorised again: the others' factors are as they were (a face change,
  // or a chord step on the same face). Returns -1, or the stage whose Q_FF
  // is not positive definite.
  int factorise_stages(const Indices<kMax>& held, T tau) {
    const int N = horizon();
    const int first = tau == factorised_tau_ ? last_changed_stage(held) : N - 1;
    border_.clear();
    factorised_tau_ = -T(1);  // until this factorisation succeeds
    factorised_held_ = held;
    if (first == N - 1) largest_pivot_ = T(0);
    const int failed =
        on_stages([&](auto& stages) { return stages.factorise(first, held, tau, largest_pivot_); });
    if (failed < 0) factorised_tau_ = tau;
    return failed;
  }

  // The last stage whose held inputs differ from the factors' face, or -1.
  int last_changed_stage(const Indices<kMax>& held) const {
    const int N = horizon();
    int k = N - 1;
    while (k >= 0 && held[k] == factorised_held_[k] && held[N + k] == factorised_held_[N + k]) --k;
    return k;
  }

  // v <- the solve on the factors' face (zero at its held variables).
  void factored_solve(Vector<T, kMax>& v) {
    on_stages([&](auto& stages) { stages.solve(v); });
  }

  Vector<T, kMax> scratch_;        // over all 2N inputs, for the sweeps
  Indices<kMax> factorised_held_;  // the face of the factors
  FaceBorder<T, kMax> border_;     // variables held since they were formed
  StageForm<T, 4> stages_;
  StageForm<T, 6> rate_stages_;  // in use when the input-rate term is on
  bool rate_ = false;
  T largest_pivot_ = T(0);
  T factorised_tau_ = -T(1);  // of the factors; -1: there are none
};

}  // namespace hst::projected_newton
