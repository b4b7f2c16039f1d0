#include "solvers/projected_newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/config_error.hpp"
#include "solvers/convergence_check.hpp"
#include "solvers/stage_form.hpp"

namespace hst {
namespace {

// Inputs are of order one: a step below this changes them by a few ulps only.
constexpr double kRoundingStep = 8.0 * std::numeric_limits<double>::epsilon();
// A decrease the Newton model predicts below this fraction of |J| is no
// decrease: three orders below what the framework's check refutes.
constexpr double kNegligibleDecrease = 1e-12;
// A full step this short (largest change in u) leaves H for the next step.
constexpr double kChordStep = 1e-3;
// Growths of the regularisation tau (times 4 each) before giving up: from
// 1e-8 of the largest pivot, 64 reach 3e30 of it, past any finite H's need
// (its order times 2N); only an overflowing H exhausts them.
constexpr int kMaxRegularisations = 64;

// The iteration, on vectors and matrices of at most kMax entries per side:
// fixed-capacity storage for small horizons (no heap at all), dynamic storage
// allocated once before the loop otherwise. The quadratic model is the dense
// Hessian, or its stage form with a Riccati recursion for the face's step
// (`structured`: no 2N x 2N matrix is formed or stored).
template <int kMax>
class Iteration {
 public:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
  using Indices = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMax, 1>;

  // Storage for OCPs of this horizon, kept by the solver from one solve to
  // the next (the closed loop solves the same size again and again).
  Iteration(int horizon, bool structured, const ProjectedNewtonOptions& options)
      : options_(options),
        structured_(structured),
        n_(2 * horizon),
        workspace_(horizon),
        u_(n_),
        g_(n_),
        d_(n_),
        Hd_(n_),
        trial_(n_),
        free_(n_),
        held_(n_),
        factorised_held_(n_),
        factor_(structured ? 0 : n_, structured ? 0 : n_),
        rhs_(n_),
        inverse_pivot_(n_),
        H_(structured ? 0 : n_, structured ? 0 : n_),
        stages_(structured ? horizon : 0),
        rate_stages_(structured ? horizon : 0),
        full_(n_) {}

  int horizon() const { return workspace_.horizon(); }
  bool structured() const { return structured_; }

  void run(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
    ocp_ = &ocp;
    rate_ = ocp.has_input_rate();
    const Eigen::VectorXd& lower = ocp_->lower_bounds();
    const Eigen::VectorXd& upper = ocp_->upper_bounds();
    u_ = request.initial;
    double J = evaluate(u_, true, result);
    bool hessian_at_u = true;  // else H is from the previous point, a short step away
    int stalled = 0;           // consecutive steps that decreased J only within rounding
    double previous_step = std::numeric_limits<double>::infinity();
    // Where rounding stops the Newton iteration (a step too short to move u,
    // a line search that finds nothing, decreases within rounding) while the
    // model still predicts a decrease, the framework's own check
    // (convergence_check.hpp) decides: converged if it finds no lower point,
    // else the iteration goes on from the point it found. Returns true to stop.
    const auto stop_if_verified = [&] {
      const VerificationResult check =
          verify_stationarity(*ocp_, Eigen::VectorXd(u_), Eigen::VectorXd(g_), J);
      result.cost_evaluations += check.cost_evaluations;
      if (check.verified()) {
        result.status = SolveStatus::kConverged;
        result.message =
            "converged: no step along the gradient or Newton arc lowers J beyond "
            "1e-9 |J|";
        return true;
      }
      u_ = check.best_point;
      J = evaluate(u_, true, result);
      hessian_at_u = true;
      stalled = 0;
      previous_step = std::numeric_limits<double>::infinity();
      return false;
    };
    for (;;) {
      const double pg = ocp_->projected_gradient_norm(u_, g_);
      if (pg <= options_.tolerance) {
        result.status = SolveStatus::kConverged;
        break;
      }
      if (!std::isfinite(J) || !g_.allFinite() || !model_is_finite()) {
        result.status = SolveStatus::kNumericalError;
        result.message = "non-finite cost or derivatives";
        break;
      }
      if (result.iterations >= request.max_iterations) {
        result.status = SolveStatus::kIterationLimit;
        break;
      }
      if (request.past_deadline()) {
        result.status = SolveStatus::kTimeLimit;
        break;
      }

      // Epsilon-active set: near a bound with the gradient pushing outward.
      const double epsilon = std::min(options_.active_set_epsilon, pg);
      for (int i = 0; i < n_; ++i) {
        const bool at_lower = u_[i] <= lower[i] + epsilon && g_[i] > 0.0;
        const bool at_upper = u_[i] >= upper[i] - epsilon && g_[i] < 0.0;
        held_[i] = at_lower || at_upper;
      }
      const double tau = newton_direction(result);
      if (std::isnan(tau)) {
        result.status = SolveStatus::kNumericalError;
        result.message = "the Hessian could not be made positive definite (overflow)";
        break;
      }
      const bool regularised = tau > 0.0;
      // The decrease the quadratic model predicts for the full step.
      const double predicted = -g_.dot(d_) - 0.5 * d_.dot(Hd_);
      const bool model_says_optimal =
          !regularised && predicted <= kNegligibleDecrease * std::abs(J);
      if (model_says_optimal) {
        result.status = SolveStatus::kConverged;
        result.message = "converged: the Newton model predicts a decrease below 1e-12 |J|";
        break;
      }

      // A full step that no longer moves u beyond rounding cannot improve it.
      trial_ = (u_ + d_).cwiseMax(lower).cwiseMin(upper);
      const double step_size = (trial_ - u_).cwiseAbs().maxCoeff();
      if (step_size <= kRoundingStep) {
        if (stop_if_verified()) break;
        continue;
      }

      // Armijo search along P(u + alpha d), which is u + alpha d for alpha
      // <= 1 (u + d lies in the box). Rounding in J is allowed for near the
      // optimum. The full step, accepted nearly always, is tried with the
      // derivatives the next iteration needs: one evaluation then gives them
      // and J (g and H at u are not needed once d and the slope are known).
      // After a short, contracting, unregularised full step H has barely
      // changed, and the next step reuses it (a chord step, whose rate is the
      // relative change of H, about the step size): that saves two thirds of
      // an evaluation, and convergence is tested on the gradient alone.
      const bool chord_next =
          !regularised && step_size <= kChordStep && step_size <= 0.1 * previous_step;
      const double noise = 16.0 * std::numeric_limits<double>::epsilon() * std::abs(J);
      const double slope = -g_.dot(d_);
      double alpha = 1.0, J_trial = J;
      bool accepted = false;
      for (int trial = 0; trial < 60; ++trial, alpha *= options_.backtracking) {
        if (trial == 0) {  // trial_ is already u + d, clipped against rounding
          J_trial = evaluate(trial_, !chord_next, result);
        } else {
          trial_ = (u_ + alpha * d_).cwiseMax(lower).cwiseMin(upper);
          J_trial = ocp_->cost(trial_);
          ++result.cost_evaluations;
        }
        if (J - J_trial >= options_.armijo * alpha * slope - noise) {
          accepted = true;
          break;
        }
      }
      if (!accepted && !hessian_at_u) {  // the previous point's H misled: refresh it
        J = evaluate(u_, true, result);
        hessian_at_u = true;
        continue;
      }
      if (!accepted) {
        // The Newton direction found nothing: the check decides, with g and
        // H at u again (the first trial point overwrote them).
        J = evaluate(u_, true, result);
        hessian_at_u = true;
        if (stop_if_verified()) break;
        continue;
      }
      // Accepted only within rounding in J, twice running: Newton steps no
      // longer find a decrease that double precision can show, so the point
      // is as good as this method gets (its projected gradient can stay above
      // the 16 eps ||H|| floor when H is badly conditioned).
      stalled = J - J_trial <= noise && hessian_at_u ? stalled + 1 : 0;
      u_ = trial_;
      ++result.iterations;
      previous_step = step_size;
      if (alpha == 1.0) {
        J = J_trial;
        hessian_at_u = !chord_next;
      } else {
        J = evaluate(u_, true, result);
        hessian_at_u = true;
      }
      if (stalled >= 2) {  // Newton steps no longer lower J beyond rounding
        if (stop_if_verified()) break;
      }
    }
    result.u = u_;
  }

 private:
  // J and g at `at`, with the Hessian (dense, or its stage form) when asked for.
  double evaluate(const Vector& at, bool with_hessian, SolveResult& result) {
    ++result.cost_evaluations;
    ++result.gradient_evaluations;
    if (!with_hessian) return ocp_->cost_gradient(at, g_, workspace_);
    ++result.hessian_evaluations;
    if (structured_) {
      const double J = ocp_->cost_gradient_stage_hessians(at, g_, options_.hessian, workspace_);
      factorised_tau_ = -1.0;  // a new stage form
      on_stages([&](auto& stages) { stages.load(*ocp_, workspace_); });
      return J;
    }
    return options_.hessian == HessianKind::kExact
               ? ocp_->cost_gradient_hessian(at, g_, H_, workspace_)
               : ocp_->cost_gradient_gauss_newton(at, g_, H_, workspace_);
  }

  // The stage form in use: with the previous input in the stage state when
  // the input-rate term is on (stage_form.hpp).
  template <typename F>
  decltype(auto) on_stages(F&& f) {
    return rate_ ? f(rate_stages_) : f(stages_);
  }

  bool model_is_finite() {
    if (!structured_) return H_.allFinite();
    return on_stages([](const auto& stages) { return stages.is_finite(); });
  }

  // out = H v.
  void multiply(const Vector& v, Vector& out) {
    if (!structured_) {
      out.noalias() = H_ * v;
      return;
    }
    on_stages([&](auto& stages) { stages.multiply(v, out); });
  }

  // The step d minimising the quadratic model m(d) = g.d + d.(H + tau I)d / 2
  // over the box l <= u + d <= up, by a primal active-set loop started from
  // the epsilon-active set: the held variables go to their bounds, the free
  // ones move towards the minimiser on that face. A free variable the move
  // would carry past its bound stops there and is held; on the face's
  // minimiser, the held variable whose multiplier has the wrong sign (m falls
  // moving it into the box) is released. Each change lowers m, so d is a
  // descent direction; the loop makes at most 2n + 1 changes. Without it, a
  // variable next to its bound whose Newton step points outward is clipped
  // every iteration while the others move as if it were free, and the method
  // crawls (250 iterations at the p99 of closed-loop torque steps, 6 of 2400
  // at the 500 limit; now 15 and none). tau is chosen on the first face
  // (regularise) and kept, so that every face has the same model. Returns
  // tau, with Hd_ = H d; NaN when no tau of the safeguard makes H_FF + tau I
  // positive definite.
  double newton_direction(SolveResult& result) {
    const Eigen::VectorXd& lower = ocp_->lower_bounds();
    const Eigen::VectorXd& upper = ocp_->upper_bounds();
    for (int i = 0; i < n_; ++i) {
      d_[i] = held_[i] ? (g_[i] > 0.0 ? lower[i] : upper[i]) - u_[i] : 0.0;
    }
    Hd_is_current_ = false;
    double tau = -1.0;  // not chosen yet
    for (int change = 0; change <= 2 * n_; ++change) {
      int free_count = 0;
      for (int i = 0; i < n_; ++i) {
        if (!held_[i]) free_[free_count++] = i;
      }
      if (free_count > 0) {
        if (tau < 0.0) {
          tau = regularise(free_count);
          if (std::isnan(tau)) return tau;  // no positive definite H_FF + tau I
          if (tau > 0.0) ++result.safeguarded_steps;
        } else if (factorise(free_count, tau) >= 0) {
          break;  // a released face on which H + tau I is not convex: keep d
        }
        // Newton step on the face, towards its minimiser d_F + p_F.
        update_Hd();
        for (int a = 0; a < free_count; ++a) {
          const int i = free_[a];
          rhs_[a] = -g_[i] - Hd_[i] - tau * d_[i];
        }
        solve_factorised(free_count);
        double beta = 1.0;
        int blocking = -1;
        for (int a = 0; a < free_count; ++a) {
          const double room = room_along_step(a);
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
            if (rhs_[a] != 0.0 && room_along_step(a) / rhs_[a] <= 0.0) hold(a);
          }
          continue;
        }
        for (int a = 0; a < free_count; ++a) d_[free_[a]] += beta * rhs_[a];
        Hd_is_current_ = false;
        if (blocking >= 0) {
          hold(blocking);
          continue;
        }
      }
      update_Hd();
      const int release = wrong_sign_multiplier(tau);
      if (release < 0) break;
      held_[release] = 0;
    }
    update_Hd();
    return tau;
  }

  // Hd_ = H d, unless it is already (a release leaves d where it was).
  void update_Hd() {
    if (Hd_is_current_) return;
    multiply(d_, Hd_);
    Hd_is_current_ = true;
  }

  // How far free variable a (in free order) can move in the direction of
  // the face step rhs_[a] before it meets its bound.
  double room_along_step(int a) const {
    const int i = free_[a];
    return rhs_[a] < 0.0 ? ocp_->lower_bounds()[i] - u_[i] - d_[i]
                         : ocp_->upper_bounds()[i] - u_[i] - d_[i];
  }
  // Free variable a is held at the bound its face step points to.
  void hold(int a) {
    const int i = free_[a];
    d_[i] = (rhs_[a] < 0.0 ? ocp_->lower_bounds()[i] : ocp_->upper_bounds()[i]) - u_[i];
    held_[i] = 1;
    Hd_is_current_ = false;
  }

  // The held variable whose model gradient points furthest into the box, or -1.
  int wrong_sign_multiplier(double tau) const {
    const Eigen::VectorXd& lower = ocp_->lower_bounds();
    int release = -1;
    double worst = 0.0;
    for (int i = 0; i < n_; ++i) {
      if (!held_[i]) continue;
      const double r = g_[i] + Hd_[i] + std::max(tau, 0.0) * d_[i];
      const double into_box = u_[i] + d_[i] <= lower[i] ? -r : r;
      if (into_box > worst) {
        worst = into_box;
        release = i;
      }
    }
    return release;
  }

  double regularise(int free_count) {
    return structured_ ? riccati_regularise() : dense_regularise(free_count);
  }
  // -1 on success, else where the factorisation failed.
  int factorise(int free_count, double tau) {
    return structured_ ? riccati_factorise(tau) : dense_factorise(free_count, tau);
  }
  // rhs <- (H_FF + tau I)^-1 rhs on the first free_count entries (free order).
  void solve_factorised(int free_count) {
    if (structured_) {
      riccati_solve(free_count);
    } else {
      dense_solve(free_count);
    }
  }

  // The smallest tau of the safeguard's sequence for which H_FF + tau I has a
  // Cholesky factor (Nocedal and Wright, Alg. 3.3: 0 or beta - the least
  // diagonal entry, then times 4, here also at least the shift a failed
  // factorisation proves necessary); leaves that factor in factor_. NaN
  // after kMaxRegularisations growths.
  double dense_regularise(int free_count) {
    double min_diagonal = std::numeric_limits<double>::infinity(), max_diagonal = 0.0;
    for (int a = 0; a < free_count; ++a) {
      const double h = H_(free_[a], free_[a]);
      min_diagonal = std::min(min_diagonal, h);
      max_diagonal = std::max(max_diagonal, std::abs(h));
    }
    // A small start for tau: the diagonal spans decades here, and a tau of
    // 1e-3 of its largest entry would flatten the weakly curved directions.
    const double beta = std::max(1e-8 * max_diagonal, 1e-12);
    double tau = min_diagonal > 0.0 ? 0.0 : beta - min_diagonal;
    for (int tries = 0, failed; (failed = dense_factorise(free_count, tau)) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nan("");
      tau = std::max({4.0 * tau, beta, tau + necessary_shift(failed)});
    }
    return tau;
  }

  // Cholesky factor L of H_FF + tau I in the lower triangle of factor_, or
  // the column where it fails (-1 on success: the matrix is positive
  // definite). Written out, column by column with independent updates: at
  // these sizes a general library call costs more than the arithmetic.
  int dense_factorise(int free_count, double tau) {
    for (int b = 0; b < free_count; ++b) {
      for (int a = b; a < free_count; ++a) factor_(a, b) = H_(free_[a], free_[b]);
      factor_(b, b) += tau;
    }
    for (int j = 0; j < free_count; ++j) {
      if (!(factor_(j, j) > 0.0)) return j;
      const double pivot = std::sqrt(factor_(j, j));
      factor_(j, j) = pivot;
      inverse_pivot_[j] = 1.0 / pivot;  // divisions are slow: one per column
      for (int i = j + 1; i < free_count; ++i) factor_(i, j) *= inverse_pivot_[j];
      for (int k = j + 1; k < free_count; ++k) {
        const double l_kj = factor_(k, j);
        for (int i = k; i < free_count; ++i) factor_(i, k) -= factor_(i, j) * l_kj;
      }
    }
    return -1;
  }

  // After factorise() failed at column j with pivot p <= 0: with A the
  // leading j + 1 block and v = [-A_j^-1 b; 1] (b its last column above the
  // diagonal), v.A v = p, so lambda_min <= p / |v|^2 and the shift must grow
  // by at least -p / |v|^2. A_j^-1 b = L_j^-T l, with l row j of L.
  double necessary_shift(int j) {
    double norm2 = 1.0;
    for (int i = j - 1; i >= 0; --i) {
      double w = factor_(j, i);
      for (int k = i + 1; k < j; ++k) w -= factor_(k, i) * rhs_[k];
      rhs_[i] = w * inverse_pivot_[i];
      norm2 += rhs_[i] * rhs_[i];
    }
    return -factor_(j, j) / norm2;
  }

  // rhs <- (L L^T)^-1 rhs on the first free_count entries.
  void dense_solve(int free_count) {
    for (int i = 0; i < free_count; ++i) {
      double sum = rhs_[i];
      for (int k = 0; k < i; ++k) sum -= factor_(i, k) * rhs_[k];
      rhs_[i] = sum * inverse_pivot_[i];
    }
    for (int i = free_count - 1; i >= 0; --i) {
      double sum = rhs_[i];
      for (int k = i + 1; k < free_count; ++k) sum -= factor_(k, i) * rhs_[k];
      rhs_[i] = sum * inverse_pivot_[i];
    }
  }

  // The Riccati recursion on the face (stage_form.hpp). With the same stage
  // form and tau as the last factorisation, only the last stage whose held
  // inputs changed and the stages before it are factorised again: the
  // others' factors are as they were (a face change, or a chord step on the
  // same face). Returns -1, or the stage whose Q_FF is not positive definite.
  int riccati_factorise(double tau) {
    const int N = horizon();
    int first = N - 1;
    if (tau == factorised_tau_) {
      while (first >= 0 && held_[first] == factorised_held_[first] &&
             held_[N + first] == factorised_held_[N + first]) {
        --first;
      }
    }
    factorised_tau_ = -1.0;  // until this factorisation succeeds
    factorised_held_ = held_;
    if (first == N - 1) largest_pivot_ = 0.0;
    const int failed = on_stages(
        [&](auto& stages) { return stages.factorise(first, held_, tau, largest_pivot_); });
    if (failed < 0) factorised_tau_ = tau;
    return failed;
  }

  // The safeguard's sequence for the stage form: 0, then from 1e-8 of the
  // largest pivot seen, times 4 until every stage's Q_FF is positive definite.
  double riccati_regularise() {
    double tau = 0.0;
    for (int tries = 0; riccati_factorise(tau) >= 0; ++tries) {
      if (tries == kMaxRegularisations || !std::isfinite(tau)) return std::nan("");
      tau = std::max(4.0 * tau, std::max(1e-8 * largest_pivot_, 1e-12));
    }
    return tau;
  }

  // (H_FF + tau I) p = rhs on the face, by the Riccati factors.
  void riccati_solve(int free_count) {
    full_.setZero();
    for (int a = 0; a < free_count; ++a) full_[free_[a]] = rhs_[a];
    on_stages([&](auto& stages) { stages.solve(full_); });
    for (int a = 0; a < free_count; ++a) rhs_[a] = full_[free_[a]];
  }

  const Ocp* ocp_ = nullptr;
  const ProjectedNewtonOptions& options_;
  bool structured_;
  int n_;
  OcpWorkspace workspace_;
  Vector u_, g_, d_, Hd_, trial_;
  Indices free_;             // the free variables, in order
  Indices held_;             // 1 where a variable is held at a bound (the face)
  Indices factorised_held_;  // the face of the Riccati factors in stages_
  Matrix factor_;
  Vector rhs_, inverse_pivot_;
  Matrix H_;
  StageForm<4> stages_;
  StageForm<6> rate_stages_;  // in use when the input-rate term is on
  bool rate_ = false;
  Vector full_;  // a vector over all 2N inputs, for the Riccati sweeps
  double largest_pivot_ = 0.0;
  bool Hd_is_current_ = false;
  double factorised_tau_ = -1.0;  // and their tau; -1: there are none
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
  if (options_.hessian == HessianKind::kGaussNewton && !ocp.is_sum_of_squares()) {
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
