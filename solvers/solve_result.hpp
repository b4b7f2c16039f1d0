// What every solver returns (modelled on Ceres' Solver::Summary): the point,
// the framework-measured cost, bound violation, first-order optimality and
// time, the back end's own counts, a shared status and the native outcome.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "core/enum_names.hpp"

namespace hst {

enum class SolveStatus {
  kConverged,       // the back end's convergence test was met, and the framework verified it
  kNotConverged,    // the back end claimed convergence; the framework's check refuted it
  kCompleted,       // a fixed-iteration method ran its configured iterations
  kIterationLimit,  // stopped by an iteration or evaluation budget
  kTimeLimit,       // stopped by a wall-time budget
  kNumericalError,  // non-finite values, or a point the framework cannot use
  kInvalidInput,    // the problem or the initial guess was rejected
  kSolverError,     // the back end failed or threw
};

inline constexpr EnumNames<SolveStatus, 8> kSolveStatusNames{{
    {SolveStatus::kConverged, "converged"},
    {SolveStatus::kNotConverged, "not_converged"},
    {SolveStatus::kCompleted, "completed"},
    {SolveStatus::kIterationLimit, "iteration_limit"},
    {SolveStatus::kTimeLimit, "time_limit"},
    {SolveStatus::kNumericalError, "numerical_error"},
    {SolveStatus::kInvalidInput, "invalid_input"},
    {SolveStatus::kSolverError, "solver_error"},
}};

inline std::string_view to_string(SolveStatus s) { return enum_name(kSolveStatusNames, s); }

// Where a solve starts. kZeros is the paper's u_opt = 0 (projected onto the
// box, so u_M starts at eps_M); kWarmStart is the caller's guess, projected:
// in closed loop the previous solution shifted one step (core/shift.hpp).
// kPrevious is the guess too, but the closed loop hands it the previous
// solution unshifted: the other reading of the paper's listing, where u_opt
// is kept from the previous sample. A solver told to start from a guess
// starts from zeros when it is given none.
enum class InitialGuess { kZeros, kWarmStart, kPrevious };

inline constexpr EnumNames<InitialGuess, 3> kInitialGuessNames{
    {{InitialGuess::kZeros, "zeros"},
     {InitialGuess::kWarmStart, "warm_start"},
     {InitialGuess::kPrevious, "previous"}}};

inline std::string_view to_string(InitialGuess g) { return enum_name(kInitialGuessNames, g); }

// A usable answer: converged, or finished as configured.
inline bool is_success(SolveStatus s) {
  return s == SolveStatus::kConverged || s == SolveStatus::kCompleted;
}

struct SolveResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::string solver;
  Eigen::VectorXd u;  // [u_M,1..N, u_P,1..N]
  SolveStatus status = SolveStatus::kSolverError;
  int native_status = 0;  // the back end's own return code
  std::string message;    // the back end's own words, or the framework's
  InitialGuess initial_guess = InitialGuess::kZeros;  // the start actually used

  // Measured by the framework, at the start and at the returned point.
  double initial_cost = kNaN;
  double cost = kNaN;
  double max_bound_violation = kNaN;
  double projected_gradient_norm = kNaN;  // ||P(u - g) - u||_2
  double stationarity = kNaN;             // ||P(u - g / |J|) - u||_inf (convergence_check.hpp)
  // The verification of a convergence claim: the largest decrease of J,
  // relative to |J|, along the projected-gradient arc (NaN: no claim checked).
  double verified_decrease = kNaN;
  double solve_time_s = 0.0;  // around the whole solve, set-up included
  // The calling thread's CPU time over the same span (CLOCK_THREAD_CPUTIME_ID):
  // what a neighbour on the same core does not inflate.
  double solve_cpu_time_s = 0.0;
  double setup_time_s = 0.0;  // the part of it a back end spends setting up

  // Counted by the back end.
  int iterations = 0;
  int cost_evaluations = 0;
  int gradient_evaluations = 0;
  int hessian_evaluations = 0;
  int safeguarded_steps = 0;  // updates where a safeguard replaced the plain step

  // Ready for another solve into the same storage (a controller's, with
  // no allocation): the back end's counts and words cleared.
  void clear_counts() {
    native_status = 0;
    message.clear();
    iterations = cost_evaluations = gradient_evaluations = hessian_evaluations = 0;
    safeguarded_steps = 0;
  }

  // A point a controller can apply: 2N finite inputs with a finite cost.
  bool has_usable_point() const { return u.size() > 0 && u.allFinite() && std::isfinite(cost); }
};

}  // namespace hst
