// Unscented Kalman filter on the extended model of eq. 19-24: the state
// x_e = [alpha_M, alpha_P, dp, omega_M, q_U, tau_U] with constant disturbance
// models (eq. 20), the measurement y = [dp, omega_M] (eq. 21), and the
// prediction discretised by Euler-Heun (eq. 22-23) or the other methods.
//
// Sigma points: the standard scaled UKF (Wan and van der Merwe), spread
// sqrt(n + lambda) with lambda = alpha^2 (n + kappa) - n and the weights of
// eq. 27. Eq. 26 writes the spread as eta = alpha^2 (n + kappa) itself; with
// the paper's alpha = 1, kappa = 0 the two differ (sqrt(6) against 6), and
// the standard form is the one whose weights eq. 27 belong to.
//
// The filter works in scaled units (bar, l/min) because in SI the covariance
// entries span about 24 orders of magnitude (Pa^2 against (m^3/s)^2).
#pragma once

#include <Eigen/Core>

#include "core/aliases.hpp"
#include "core/discretisation.hpp"
#include "core/model.hpp"

namespace hst {

struct UkfOptions {
  double alpha = 1.0;
  double beta = 2.0;
  double kappa = 0.0;
  Discretisation discretisation = Discretisation::kHeun;
  // Standard deviations in SI: alpha_M, alpha_P (-), dp (Pa), omega_M (rad/s),
  // q_U (m^3/s), tau_U (N m); per sampling step for the process noise.
  ExtendedState<double> process_std =
      (ExtendedState<double>() << 1e-3, 1e-3, 1e4, 0.05, 1e-7, 0.2).finished();
  ExtendedState<double> initial_std =
      (ExtendedState<double>() << 0.05, 0.05, 2e5, 2.0, 2e-6, 3.0).finished();
  double sigma_dp_Pa = 3e4;        // measurement noise of dp
  double sigma_omega_rad_s = 0.1;  // measurement noise of omega_M
};

class Ukf {
 public:
  // Throws std::invalid_argument for non-positive spreads or noise levels.
  Ukf(const HstParameters& model_parameters, const UkfOptions& options, double sampling_time_s,
      const ExtendedState<double>& x0);

  // One filter cycle: predict over Ts with u held at pump speed omega_P, then
  // correct with y = [dp (Pa), omega_M (rad/s)] measured at the end of it.
  void step(const Input<double>& u, double omega_P, const Eigen::Vector2d& y);

  ExtendedState<double> estimate() const;  // SI
  Matrix6 covariance() const;              // SI
  // Times the covariance was not positive definite and had to be repaired.
  int covariance_repairs() const { return repairs_; }

 private:
  ExtendedState<double> propagate(const ExtendedState<double>& z, const Input<double>& u,
                                  double omega_P) const;
  Eigen::Matrix<double, 6, 13> sigma_points();

  ModelCoefficients model_;
  UkfOptions options_;
  double Ts_;
  ExtendedState<double> scale_;  // SI value of one scaled unit, per state
  ExtendedState<double> z_;      // estimate, scaled
  Matrix6 P_;                    // covariance, scaled
  Matrix6 Q_;
  Eigen::Matrix2d R_;
  Matrix6 initial_P_;
  double spread_;
  Eigen::Matrix<double, 13, 1> mean_weights_, covariance_weights_;
  int repairs_ = 0;
};

}  // namespace hst
