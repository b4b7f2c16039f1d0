#include "core/ukf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

namespace hst {
namespace {

constexpr int kN = 6;
constexpr int kSigma = 2 * kN + 1;
constexpr double kLitrePerMinute = 1e-3 / 60.0;  // m^3/s

}  // namespace

Ukf::Ukf(const HstParameters& model_parameters, const UkfOptions& options, double sampling_time_s,
         const ExtendedState<double>& x0)
    : model_(model_parameters), options_(options), Ts_(sampling_time_s) {
  if (!(options.alpha > 0.0) || !(options.process_std.array() > 0.0).all() ||
      !(options.initial_std.array() > 0.0).all() || !(options.sigma_dp_Pa > 0.0) ||
      !(options.sigma_omega_rad_s > 0.0) || !(sampling_time_s > 0.0) || !x0.allFinite()) {
    throw std::invalid_argument("ukf: spreads, noise levels and Ts must be positive, x0 finite");
  }
  scale_ << 1.0, 1.0, 1e5, 1.0, kLitrePerMinute, 1.0;  // bar and l/min inside
  z_ = x0.cwiseQuotient(scale_);
  Q_ = options.process_std.cwiseQuotient(scale_).cwiseAbs2().asDiagonal();
  initial_P_ = options.initial_std.cwiseQuotient(scale_).cwiseAbs2().asDiagonal();
  P_ = initial_P_;
  R_ = Eigen::Vector2d(options.sigma_dp_Pa / scale_[kPressure], options.sigma_omega_rad_s)
           .cwiseAbs2()
           .asDiagonal();

  const double lambda = options.alpha * options.alpha * (kN + options.kappa) - kN;
  if (!(kN + lambda > 0.0))
    throw std::invalid_argument("ukf: alpha^2 (n + kappa) must be positive");
  spread_ = std::sqrt(kN + lambda);
  mean_weights_.setConstant(1.0 / (2.0 * (kN + lambda)));  // eq. 27
  covariance_weights_ = mean_weights_;
  mean_weights_[0] = lambda / (kN + lambda);
  covariance_weights_[0] = mean_weights_[0] + (1.0 - options.alpha * options.alpha + options.beta);
}

ExtendedState<double> Ukf::estimate() const { return z_.cwiseProduct(scale_); }

Matrix6 Ukf::covariance() const { return scale_.asDiagonal() * P_ * scale_.asDiagonal(); }

ExtendedState<double> Ukf::propagate(const ExtendedState<double>& z, const Input<double>& u,
                                     double omega_P) const {
  const auto f = [&](const ExtendedState<double>& x) {
    return extended_dynamics(model_, x, u, omega_P);
  };
  // Eq. 22-23 (or the chosen method) in SI, then back to scaled units.
  return integrate_step(options_.discretisation, f, ExtendedState<double>(z.cwiseProduct(scale_)),
                        Ts_)
      .cwiseQuotient(scale_);
}

Eigen::Matrix<double, 6, 13> Ukf::sigma_points() {
  // Eq. 25 with the Cholesky factor of P. Where P has lost positive
  // definiteness (rounding), it is repaired with a growing diagonal jitter,
  // and reset to its initial value as the last resort: a counted event,
  // never a NaN that spreads.
  P_ = 0.5 * (P_ + P_.transpose());
  Eigen::LLT<Matrix6> llt(P_);
  if (llt.info() != Eigen::Success) {
    ++repairs_;
    double jitter = 1e-12 * std::max(P_.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    for (int attempt = 0; attempt < 20 && llt.info() != Eigen::Success; ++attempt, jitter *= 10.0) {
      llt.compute(P_ + jitter * Matrix6::Identity());
    }
    if (llt.info() != Eigen::Success) {
      P_ = initial_P_;
      llt.compute(P_);
    } else {
      P_ += jitter / 10.0 * Matrix6::Identity();
    }
  }
  const Matrix6 L = llt.matrixL();
  Eigen::Matrix<double, 6, 13> chi;
  chi.col(0) = z_;
  for (int i = 0; i < kN; ++i) {
    chi.col(1 + i) = z_ + spread_ * L.col(i);
    chi.col(1 + kN + i) = z_ - spread_ * L.col(i);
  }
  return chi;
}

void Ukf::step(const Input<double>& u, double omega_P, const Eigen::Vector2d& y) {
  Eigen::Matrix<double, 6, 13> chi = sigma_points();
  for (int i = 0; i < kSigma; ++i) chi.col(i) = propagate(chi.col(i), u, omega_P);
  const ExtendedState<double> z_prior = chi * mean_weights_;
  const Eigen::Matrix<double, 6, 13> dx = chi.colwise() - z_prior;
  const Matrix6 P_prior = dx * covariance_weights_.asDiagonal() * dx.transpose() + Q_;

  // Measurement (eq. 21): dp and omega_M, linear in the state.
  const Eigen::Matrix<double, 2, 13> gamma = chi.middleRows<2>(kPressure);
  const Eigen::Vector2d y_prior = gamma * mean_weights_;
  const Eigen::Matrix<double, 2, 13> dy = gamma.colwise() - y_prior;
  const Eigen::Matrix2d P_y = dy * covariance_weights_.asDiagonal() * dy.transpose() + R_;
  const Eigen::Matrix<double, 6, 2> P_xy = dx * covariance_weights_.asDiagonal() * dy.transpose();
  const Eigen::Matrix<double, 6, 2> K = P_xy * P_y.inverse();

  const Eigen::Vector2d y_scaled(y[0] / scale_[kPressure], y[1]);
  z_ = z_prior + K * (y_scaled - y_prior);
  P_ = P_prior - K * P_y * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace hst
