// Eq. 9 against values computed by hand (independently, from the printed
// equations), and steady states of rostock_like against docs/parameters.md.
#include "core/model.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/discretisation.hpp"

namespace hst {
namespace {

constexpr double kPumpSpeed700Rpm = 700.0 * 2.0 * std::numbers::pi / 60.0;

struct HandComputed {
  State<double> x;
  Input<double> u;
  Exogenous exogenous;
  State<double> dx;
  double torque;
};

// Eq. 9 evaluated by hand at two points.
std::vector<HandComputed> hand_computed() {
  return {{State<double>(0.5, 0.5, 1e6, 50.0),
           Input<double>(0.8, 0.2),
           {73.3, 1e-6, 2.0},
           State<double>(2.0, -3.0, 59485724.54982405, -6.088659653235606),
           2.2822680693528787},
          {State<double>(1.0, -0.4, -2e5, 10.0),
           Input<double>(0.3, 1.0),
           {73.3, 0.0, 0.0},
           State<double>(-4.666666666666667, 14.0, -228753805.75512898, -5.956338406573069),
           -0.8912676813146139}};
}

TEST(Model, MatchesHandComputedValues) {
  const ModelCoefficients p(rostock_like());
  const std::vector<HandComputed> cases = hand_computed();
  for (const HandComputed& c : cases) {
    const State<double> dx = dynamics(p, c.x, c.u, c.exogenous);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(dx[i], c.dx[i], 1e-9 * std::abs(c.dx[i])) << i;
    EXPECT_NEAR(hydraulic_torque(p, c.x, displacements(p, c.x)), c.torque, 1e-12);
  }
}

// Eq. 19: the disturbances are states of their own, constant, and enter
// eq. 9 as q_U and tau_U: checked against the hand-computed values, not
// against dynamics(), which extended_dynamics calls.
TEST(Model, ExtendedDynamicsAddsConstantDisturbances) {
  const ModelCoefficients p(rostock_like());
  int checked = 0;
  for (const HandComputed& c : hand_computed()) {
    ExtendedState<double> xe;
    xe << c.x, c.exogenous.q_U, c.exogenous.tau_U;
    const ExtendedState<double> dxe = extended_dynamics(p, xe, c.u, c.exogenous.omega_P);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(dxe[i], c.dx[i], 1e-9 * std::abs(c.dx[i])) << i;
    EXPECT_EQ(dxe[kLeakage], 0.0);
    EXPECT_EQ(dxe[kTorqueDisturbance], 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

// The plant's disturbances of eq. 28 at steady state (d omega/dt = 0, so the
// inertial part of tau_U vanishes), integrated by RK4 at 1 ms until settled.
State<double> settle(double u_M, double u_P) {
  const ModelCoefficients p(rostock_like());
  const Input<double> u(u_M, u_P);
  const auto f = [&](const State<double>& x) {
    const double q_U = 1e-12 * x[kPressure];
    const double tau_U = 7.0 * std::tanh(x[kOmegaM] / 0.1);
    return dynamics(p, x, u, kPumpSpeed700Rpm, q_U, tau_U);
  };
  State<double> x(u_M, u_P, 0.0, 0.0);
  for (int i = 0; i < 60000; ++i) x = integrate_step(Discretisation::kRk4, f, x, 1e-3);
  return x;
}

struct SteadyState {
  double u_M, u_P, omega_M, dp_bar;  // dp_bar < 0: not given
};

void PrintTo(const SteadyState& value, std::ostream* out) {
  *out << "u_M=" << value.u_M << " u_P=" << value.u_P;
}

class RostockLikeSteadyState : public testing::TestWithParam<SteadyState> {};

TEST_P(RostockLikeSteadyState, MatchesParameterNotes) {
  const SteadyState expected = GetParam();
  const State<double> x = settle(expected.u_M, expected.u_P);
  EXPECT_NEAR(x[kOmegaM], expected.omega_M, 0.005 * expected.omega_M);
  if (expected.dp_bar > 0) {
    EXPECT_NEAR(x[kPressure] / 1e5, expected.dp_bar, 0.005 * expected.dp_bar);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, RostockLikeSteadyState,
                         testing::Values(SteadyState{1.0, 1.0, 73.1, 20.6},
                                         SteadyState{0.6, 1.0, 119.0, 38.7},
                                         SteadyState{0.3, 1.0, 233.7, 101.8},
                                         SteadyState{1.0, 0.2, 14.0, -1},
                                         SteadyState{1.0, 0.6, 42.8, -1}));

TEST(Discretisation, OrdersOfAccuracyOnLinearDecay) {
  // x' = -x over one step h: local errors O(h^2), O(h^3), O(h^5).
  const auto f = [](const Eigen::Matrix<double, 1, 1>& x) {
    return Eigen::Matrix<double, 1, 1>(-x);
  };
  const Eigen::Matrix<double, 1, 1> x0(1.0);
  const double h = 0.1;
  const double exact = std::exp(-h);
  EXPECT_NEAR(integrate_step(Discretisation::kEuler, f, x0, h)[0], 1.0 - h, 1e-15);
  EXPECT_NEAR(integrate_step(Discretisation::kHeun, f, x0, h)[0], 1.0 - h + h * h / 2, 1e-15);
  EXPECT_NEAR(integrate_step(Discretisation::kRk4, f, x0, h)[0], exact, 1e-7);
}

}  // namespace
}  // namespace hst

namespace hst {
namespace {

// omega_n^2 is the determinant of eq. 9's (dp, omega) Jacobian block, -2 zeta omega_n its trace,
// here by central differences at the full motor setting; stiffer or lighter rigs scale it.
TEST(Model, HydraulicNaturalFrequencyAndDampingRatioAreThoseOfThePressureSpeedPair) {
  const HstParameters p = rostock_like();
  const ModelCoefficients c(p);
  const State<double> x(1.0, 0.5, 2e6, 60.0);
  const Input<double> u(1.0, 0.5);
  Eigen::Matrix2d jacobian;
  for (int j = 0; j < 2; ++j) {
    const int state = j == 0 ? kPressure : kOmegaM;
    const double h = j == 0 ? 10.0 : 1e-4;
    State<double> plus = x, minus = x;
    plus[state] += h;
    minus[state] -= h;
    const State<double> d = (dynamics(c, plus, u, kPumpSpeed700Rpm, 0.0, 0.0) -
                             dynamics(c, minus, u, kPumpSpeed700Rpm, 0.0, 0.0)) /
                            (2 * h);
    jacobian.col(j) << d[kPressure], d[kOmegaM];
  }
  const double omega_n = hydraulic_natural_frequency(p);
  EXPECT_NEAR(omega_n * omega_n, jacobian.determinant(), 1e-6 * omega_n * omega_n);
  EXPECT_NEAR(omega_n, 11.5, 0.05) << "docs/parameters.md";
  HstParameters stiffer = p;
  stiffer.C_H /= 4.0;
  EXPECT_NEAR(hydraulic_natural_frequency(stiffer), 2.0 * omega_n, 1e-9 * omega_n);
  // The damping ratio from the same Jacobian: its eigenvalues are
  // -zeta omega_n +- i omega_n sqrt(1 - zeta^2), so the trace is
  // -2 zeta omega_n.
  const double zeta = hydraulic_damping_ratio(p);
  EXPECT_NEAR(-jacobian.trace() / (2.0 * omega_n), zeta, 1e-6 * zeta);
  EXPECT_NEAR(zeta, 0.0065, 0.0001) << "docs/parameters.md";
  HstParameters damped = p;
  damped.d_V *= 10.0;
  EXPECT_NEAR(hydraulic_damping_ratio(damped), 10.0 * zeta, 1e-9 * zeta);
}

}  // namespace
}  // namespace hst
