// The UKF of eq. 19-27: with no noise and constant disturbances it finds the
// true q_U and tau_U; over a long noisy run the covariance stays positive
// definite without repairs, and the measured states' variances below their
// sensors'.
#include "core/ukf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <random>

namespace hst {
namespace {

constexpr double kTs = 0.05;
constexpr double kPump = 73.3;

// The truth: eq. 9 with constant disturbances, either exactly the filter's
// prediction model (Euler-Heun over Ts) or RK4 at 1 ms.
State<double> simulate(const ModelCoefficients& c, State<double> x, const Input<double>& u,
                       double q_U, double tau_U, bool fine = true) {
  const auto f = [&](const State<double>& s) { return dynamics(c, s, u, kPump, q_U, tau_U); };
  if (!fine) return integrate_step(Discretisation::kHeun, f, x, kTs);
  for (int i = 0; i < 50; ++i) x = integrate_step(Discretisation::kRk4, f, x, kTs / 50);
  return x;
}

Input<double> input_at(int k) {
  return Input<double>(0.8 + 0.2 * std::cos(0.05 * k), 0.6 + 0.3 * std::sin(0.03 * k));
}

struct DisturbanceErrors {
  double q_U, tau_U;  // relative errors of the estimates after 400 steps
  int repairs;
  double omega_error;
};

// Constant disturbances found from exact measurements, starting 100 % off in
// q_U and 50 % in tau_U; the truth is the filter's own Euler-Heun model, or
// RK4 at 1 ms.
DisturbanceErrors disturbance_errors(bool fine_truth, Discretisation filter_model) {
  const HstParameters p = rostock_like();
  const ModelCoefficients c(p);
  const double q_U = 2.0e-6, tau_U = 8.0;
  State<double> x(1.0, 0.6, 2.2e6, 55.0);
  ExtendedState<double> guess;
  guess << 0.9, 0.5, 2.0e6, 50.0, 0.0, 4.0;  // disturbances unknown
  UkfOptions options;
  options.discretisation = filter_model;
  options.sigma_dp_Pa = 1e3;  // measurements are exact; R only keeps P_y regular
  options.sigma_omega_rad_s = 1e-3;
  Ukf ukf(p, options, kTs, guess);
  for (int k = 0; k < 400; ++k) {
    const Input<double> u = input_at(k);
    x = simulate(c, x, u, q_U, tau_U, fine_truth);
    ukf.step(u, kPump, Eigen::Vector2d(x[kPressure], x[kOmegaM]));
  }
  const ExtendedState<double> e = ukf.estimate();
  return {std::abs(e[kLeakage] - q_U) / q_U, std::abs(e[kTorqueDisturbance] - tau_U) / tau_U,
          ukf.covariance_repairs(), std::abs(e[kOmegaM] - x[kOmegaM])};
}

// What the filter's own model produces it can explain exactly: the
// disturbances converge (to 1e-3 in 400 steps, a thousandth of the initial
// errors).
TEST(Ukf, FindsTheConstantDisturbancesOfItsOwnModel) {
  const DisturbanceErrors e = disturbance_errors(false, Discretisation::kHeun);
  EXPECT_LT(e.q_U, 1e-3);
  EXPECT_LT(e.tau_U, 1e-3);
  EXPECT_LT(e.omega_error, 0.01);
  EXPECT_EQ(e.repairs, 0);
}

// Against a finer truth the disturbance estimates absorb the model's
// discretisation error, so a more accurate filter model leaves less of it:
// RK4's estimates are nearer the truth than Euler-Heun's, and both learn
// (nearer than the guess).
TEST(Ukf, AMoreAccurateModelAbsorbsLessOfAFinerTruth) {
  const DisturbanceErrors heun = disturbance_errors(true, Discretisation::kHeun);
  const DisturbanceErrors rk4 = disturbance_errors(true, Discretisation::kRk4);
  EXPECT_LT(rk4.q_U, heun.q_U);
  EXPECT_LT(rk4.tau_U, heun.tau_U);
  EXPECT_LT(heun.q_U, 1.0);
  EXPECT_LT(heun.tau_U, 0.5);
  EXPECT_EQ(heun.repairs + rk4.repairs, 0);
  std::cout << "q_U, tau_U relative errors: Euler-Heun " << heun.q_U << ", " << heun.tau_U
            << "; RK4 " << rk4.q_U << ", " << rk4.tau_U << "\n";
}

// For a state measured directly with noise variance R, the Kalman update
// leaves the variance (1/P_prior + 1/R)^-1 < R: dp and omega_M must end each
// step below their sensors' variances. (Symmetry is not checked: the filter
// symmetrises P itself.)
TEST(Ukf, CovarianceStaysPositiveDefiniteAndBelowTheSensorNoise) {
  const HstParameters p = rostock_like();
  const ModelCoefficients c(p);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  State<double> x(1.0, 0.5, 1.8e6, 45.0);
  ExtendedState<double> guess;
  guess << 1.0, 0.5, 1.8e6, 45.0, 1.8e-6, 7.0;
  const UkfOptions options;
  Ukf ukf(p, options, kTs, guess);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Input<double> u = input_at(k);
    x = simulate(c, x, u, 1.8e-6, 7.0 + std::sin(0.01 * k));
    const Eigen::Vector2d y(x[kPressure] + options.sigma_dp_Pa * noise(rng),
                            x[kOmegaM] + options.sigma_omega_rad_s * noise(rng));
    ukf.step(u, kPump, y);
    if (k % 100 != 99) continue;
    // In the filter's own scaled units, where the entries are comparable.
    const ExtendedState<double> unit =
        (ExtendedState<double>() << 1, 1, 1e5, 1, 1e-3 / 60, 1).finished();
    const Matrix6 P =
        unit.cwiseInverse().asDiagonal() * ukf.covariance() * unit.cwiseInverse().asDiagonal();
    ASSERT_TRUE(P.allFinite()) << "step " << k;
    const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(P);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "step " << k;
    const Matrix6 P_si = ukf.covariance();
    EXPECT_LT(P_si(kPressure, kPressure), options.sigma_dp_Pa * options.sigma_dp_Pa) << k;
    EXPECT_LT(P_si(kOmegaM, kOmegaM), options.sigma_omega_rad_s * options.sigma_omega_rad_s) << k;
    ++checked;
  }
  EXPECT_EQ(checked, 30);
  EXPECT_EQ(ukf.covariance_repairs(), 0) << "a repair would hide a covariance gone indefinite";
  EXPECT_TRUE(ukf.estimate().allFinite());
  EXPECT_NEAR(ukf.estimate()[kOmegaM], x[kOmegaM], 1.0);
}

TEST(Ukf, RejectsNonPositiveNoise) {
  UkfOptions options;
  options.sigma_dp_Pa = 0.0;
  EXPECT_THROW(Ukf(rostock_like(), options, kTs, ExtendedState<double>::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hst
