#include "solvers/control_kernel.hpp"

#include <utility>

namespace hst {

template <typename T>
OcpDefinition ControlKernel<T>::first_step(const OcpDefinition& ocp) {
  OcpDefinition d = ocp;
  d.reference = Eigen::VectorXd::Zero(ocp.horizon);  // every step's window, overwritten
  return d;
}

template <typename T>
ControlKernel<T>::ControlKernel(const OcpDefinition& ocp, Ukf estimator, WarmStart warm,
                                StepSolver<T>& solver, Input<double> initial_input)
    : next_(first_step(ocp)),
      problem_(next_),
      estimator_(std::move(estimator)),
      warm_(warm),
      solver_(solver),
      held_(initial_input),
      estimate_(estimator_.estimate()),
      previous_(Eigen::VectorXd::Zero(2 * ocp.horizon)),
      guess_(previous_) {
  solved_.u.resize(2 * ocp.horizon);
  solved_.message.reserve(160);  // a real-time solver's words fit: no allocation in a step
}

template <typename T>
void ControlKernel<T>::correct(const Eigen::Vector2d& y) {
  estimator_.step(held_, last_omega_P_, y);
}

template <typename T>
bool ControlKernel<T>::control(double omega_P, const double* reference) {
  estimate_ = estimator_.estimate();
  if (!estimate_.allFinite()) return false;
  const int N = problem_.horizon();
  next_.x0 = estimate_.head<4>();
  next_.previous_input = held_;
  next_.exogenous = {omega_P, estimate_[kLeakage], estimate_[kTorqueDisturbance]};
  next_.reference = Eigen::Map<const Eigen::VectorXd>(reference, N);
  problem_.update_step(next_);
  last_omega_P_ = omega_P;
  solver_.solve(problem_, warm_guess(), solved_);
  if (solved_.has_usable_point()) {
    held_ = Input<double>(solved_.u[0], solved_.u[N]);
    previous_ = solved_.u;
    has_previous_ = true;
  }  // otherwise the last input is held
  return true;
}

template <typename T>
const Eigen::VectorXd* ControlKernel<T>::warm_guess() {
  if (!warm_.enabled || !has_previous_) return nullptr;
  if (!warm_.shifted) return &previous_;
  shift_into(previous_, warm_.shift, guess_);
  return &guess_;
}

template class ControlKernel<double>;
template class ControlKernel<float>;

}  // namespace hst
