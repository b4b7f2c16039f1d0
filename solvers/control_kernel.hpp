// One NMPC control step (Fig. 7), the code a controller runs on the host
// and on a target alike: the UKF corrected by the measurement (eq. 25-28),
// the problem moved to the step in place (eq. 29-30 at the new x0,
// disturbances and reference window), the solve from the previous
// solution shifted (eq. 14), and the input to apply. Everything is made in
// the constructor: a step allocates nothing beyond what its solver does,
// and the real-time solvers (realtime_solvers.hpp) allocate nothing.
#pragma once

#include <Eigen/Core>

#include "core/ocp.hpp"
#include "core/shift.hpp"
#include "core/ukf.hpp"
#include "solvers/solve_result.hpp"

namespace hst {

// The solve inside a control step.
template <typename T>
class StepSolver {
 public:
  virtual ~StepSolver() = default;
  // Solves `ocp` into `result`, from `warm` (2N values) or, without one,
  // from the solver's own zero start.
  virtual void solve(const BasicOcp<T>& ocp, const Eigen::VectorXd* warm, SolveResult& result) = 0;
};

// How the previous solution becomes the next solve's start.
struct WarmStart {
  bool enabled = true;
  bool shifted = true;  // false: the previous solution as it is (InitialGuess::kPrevious)
  Shift shift = Shift::kRepeatLast;
};

template <typename T>
class ControlKernel {
 public:
  // `ocp` fixes what stays from step to step: the model, cost, horizon,
  // Ts and discretisation. `initial_input` is held until a solve gives one.
  ControlKernel(const OcpDefinition& ocp, Ukf estimator, WarmStart warm, StepSolver<T>& solver,
                Input<double> initial_input = Input<double>(1.0, 0.0));

  // The estimator over the last interval, with the input held and the pump
  // speed of the last control(), corrected by y = [dp, omega_M] measured at
  // its end. Not at the first step: nothing has been measured yet.
  void correct(const Eigen::Vector2d& y);
  // The problem at pump speed omega_P and reference r(t + i Ts), i = 1..N
  // (`reference`, N values), from the estimate; solved; the input to hold
  // over the next Ts. False when the estimate is not finite: then nothing
  // is solved and the last input stays.
  bool control(double omega_P, const double* reference);
  // A whole step: correct (when y is given), then control.
  bool step(const Eigen::Vector2d* y, double omega_P, const double* reference) {
    if (y) correct(*y);
    return control(omega_P, reference);
  }

  const ExtendedState<double>& estimate() const { return estimate_; }
  const BasicOcp<T>& problem() const { return problem_; }
  // The last solve's result; a solve without a usable point left the input held.
  const SolveResult& solved() const { return solved_; }
  const Input<double>& input() const { return held_; }

 private:
  static OcpDefinition first_step(const OcpDefinition& ocp);
  const Eigen::VectorXd* warm_guess();

  OcpDefinition next_;  // the next step's definition, its storage kept
  BasicOcp<T> problem_;
  Ukf estimator_;
  WarmStart warm_;
  StepSolver<T>& solver_;
  Input<double> held_;
  double last_omega_P_ = 0.0;
  ExtendedState<double> estimate_;
  SolveResult solved_;
  Eigen::VectorXd previous_, guess_;
  bool has_previous_ = false;
};

extern template class ControlKernel<double>;
extern template class ControlKernel<float>;

}  // namespace hst
