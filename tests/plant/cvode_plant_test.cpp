// The CVODE plant against a fine fixed-step RK4 of the same equations, the
// implicit disturbance torque of eq. 28, the analytic Jacobian, and failures
// that end as a status.
#include "plant/cvode_plant.hpp"

#include <gtest/gtest.h>

#include "core/discretisation.hpp"

namespace hst {
namespace {

PlantDisturbances harmonic_scenario() {
  PlantDisturbances d;
  d.pump_speed_rad_s = {73.3, 5.2, 0.1};
  d.load_torque_Nm = {5.0, 5.0, 0.1};
  return d;
}

// A fixed input sequence: one input pair per 50 ms interval.
Input<double> input_at(int step) {
  return Input<double>(0.65 + 0.35 * std::cos(0.07 * step), 0.5 + 0.45 * std::sin(0.05 * step));
}

TEST(CvodePlant, AgreesWithFineRk4OverFiveSeconds) {
  const HstParameters p = rostock_like();
  const PlantDisturbances d = harmonic_scenario();
  const State<double> x0(1.0, 0.3, 1.0e6, 20.0);
  CvodePlant plant(p, d, CvodeOptions{}, x0);
  const PlantModel& model = plant.model();

  State<double> x = x0;
  double t = 0.0;
  constexpr double kTs = 0.05;
  constexpr int kSubsteps = 500;  // RK4 at 0.1 ms
  State<double> scale = x0.cwiseAbs();
  State<double> worst = State<double>::Zero();
  for (int k = 0; k < 100; ++k) {
    const Input<double> u = input_at(k);
    ASSERT_EQ(plant.advance(u, kTs), PlantStatus::kOk) << plant.message();
    for (int i = 0; i < kSubsteps; ++i) {
      const double h = kTs / kSubsteps;
      // Classical RK4 with the time-varying signals evaluated at each stage.
      const State<double> k1 = model.rhs(t, x, u);
      const State<double> k2 = model.rhs(t + h / 2, x + h / 2 * k1, u);
      const State<double> k3 = model.rhs(t + h / 2, x + h / 2 * k2, u);
      const State<double> k4 = model.rhs(t + h, x + h * k3, u);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    scale = scale.cwiseMax(x.cwiseAbs());
    worst = worst.cwiseMax((plant.state() - x).cwiseAbs());
  }
  EXPECT_NEAR(plant.time(), 5.0, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_LT(worst[i] / scale[i], 1e-6) << "state " << i;
  std::cout << "worst relative difference " << (worst.array() / scale.array()).transpose() << "\n";
}

TEST(PlantModel, SolvesEq8ForTheImplicitDisturbanceTorque) {
  // tau_U = 0.1 J_V omega' + 7 tanh(omega / 0.1) + tau_L, so
  // 1.1 J_V omega' = tau_M - d_V omega - 7 tanh(omega / 0.1) - tau_L.
  const HstParameters p = rostock_like();
  PlantDisturbances d;
  d.load_torque_Nm = {3.0, 0.0, 0.0};
  const PlantModel model(p, d);
  const State<double> x(0.8, 0.5, 2.0e6, 0.05);
  const double tau_M = p.V_M * std::sin(p.alpha_M_max * 0.8) * 2.0e6;
  const double expected = (tau_M - p.d_V * 0.05 - 7.0 * std::tanh(0.5) - 3.0) / (1.1 * p.J_V);
  EXPECT_NEAR(model.rhs(0.0, x, Input<double>(0.8, 0.5))[kOmegaM], expected, 1e-12 * expected);
  // The leakage of eq. 28 in the pressure equation: 1e-12 dp / C_H.
  const State<double> leak_free = dynamics(ModelCoefficients(p), x, Input<double>(0.8, 0.5),
                                           d.pump_speed_rad_s.at(0.0), 0.0, 0.0);
  EXPECT_NEAR(model.rhs(0.0, x, Input<double>(0.8, 0.5))[kPressure],
              leak_free[kPressure] - 1e-12 * 2.0e6 / p.C_H, 1e-6);
}

TEST(CvodePlant, SettlesAtTheSteadyStateOfTheParameterNotes) {
  // Pump and motor full at 700 rpm: 73.1 rad/s at 20.6 bar (docs/parameters.md).
  CvodePlant plant(rostock_like(), PlantDisturbances{}, CvodeOptions{},
                   State<double>(1.0, 1.0, 0.0, 0.0));
  for (int k = 0; k < 600; ++k)
    ASSERT_EQ(plant.advance(Input<double>(1.0, 1.0), 0.05), PlantStatus::kOk);
  EXPECT_NEAR(plant.state()[kOmegaM], 73.1, 0.005 * 73.1);
  EXPECT_NEAR(plant.state()[kPressure] / 1e5, 20.6, 0.005 * 20.6);
}

TEST(PlantModel, AnalyticJacobianMatchesFiniteDifferences) {
  const PlantModel model(rostock_like(), harmonic_scenario());
  const State<double> x(0.7, 0.6, 3.0e6, 90.0);
  const Input<double> u(0.9, 0.4);
  const Eigen::Matrix4d A = model.jacobian(1.3, x);
  const State<double> step(1e-6, 1e-6, 1.0, 1e-4);
  for (int j = 0; j < 4; ++j) {
    State<double> plus = x, minus = x;
    plus[j] += step[j];
    minus[j] -= step[j];
    const State<double> column =
        (model.rhs(1.3, plus, u) - model.rhs(1.3, minus, u)) / (2 * step[j]);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(A(i, j), column[i], 1e-6 * std::max(1.0, std::abs(column[i]))) << i << "," << j;
    }
  }
}

TEST(CvodePlant, IntegratorFailureIsAStatusWithTheStateReached) {
  CvodeOptions options;
  options.max_steps = 2;
  CvodePlant plant(rostock_like(), PlantDisturbances{}, options, State<double>(1.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(plant.advance(Input<double>(1.0, 1.0), 0.05), PlantStatus::kTooMuchWork);
  EXPECT_FALSE(plant.message().empty());
  EXPECT_TRUE(plant.state().allFinite());
  EXPECT_LT(plant.time(), 0.05);
  EXPECT_EQ(plant.advance(Input<double>(1.0, 1.0), 0.05), PlantStatus::kTooMuchWork);
}

TEST(CvodePlant, RejectsANonFiniteStartOrTolerance) {
  EXPECT_THROW(CvodePlant(rostock_like(), PlantDisturbances{}, CvodeOptions{},
                          State<double>(1.0, 0.0, std::nan(""), 0.0)),
               std::invalid_argument);
  CvodeOptions options;
  options.relative_tolerance = 0.0;
  EXPECT_THROW(CvodePlant(rostock_like(), PlantDisturbances{}, options, State<double>::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hst
