// Exact gradient and Hessian of J against central finite differences, at
// random interior points, for both objectives, all three discretisations and
// the cost variants (the input-rate term among them); the Gauss-Newton Hessian against the
// residuals' Jacobian; plus the OCP's own checks of its definition.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "core/ocp.hpp"
#include "random_instances.hpp"
#include "second_order_dual.hpp"

namespace hst {
namespace {

struct DerivativeCase {
  Objective objective;
  Discretisation discretisation;
  PressureTerm pressure_term;
  PressureUnit pressure_unit;
  bool input_rate = false;
};

void PrintTo(const DerivativeCase& value, std::ostream* out) {
  *out << to_string(value.objective) << "/" << to_string(value.discretisation) << "/"
       << to_string(value.pressure_term) << "/" << to_string(value.pressure_unit)
       << (value.input_rate ? "/input_rate" : "");
}

std::string case_name(const testing::TestParamInfo<DerivativeCase>& info) {
  const DerivativeCase& c = info.param;
  return std::string(to_string(c.objective)) + "_" + std::string(to_string(c.discretisation)) +
         "_" + std::string(to_string(c.pressure_term)) + "_" +
         std::string(to_string(c.pressure_unit)) + (c.input_rate ? "_input_rate" : "");
}

// A random instance of the case's variant.
Ocp case_ocp(std::mt19937& rng, const DerivativeCase& c, int horizon) {
  OcpDefinition d = testing_support::random_definition(rng, c.objective, c.discretisation, horizon);
  d.cost.pressure_term = c.pressure_term;
  d.cost.pressure_unit = c.pressure_unit;
  if (c.input_rate) {  // as strong as the tracking term, from a previous input in the box
    d.cost.weights.w_du_M = testing_support::between(rng, 0.1, 10.0) * d.cost.weights.w1;
    d.cost.weights.w_du_P = testing_support::between(rng, 0.1, 10.0) * d.cost.weights.w1;
    d.previous_input << testing_support::between(rng, d.parameters.eps_M, 1.0),
        testing_support::between(rng, -1.0, 1.0);
  }
  return Ocp(d);
}

class ExactDerivatives : public testing::TestWithParam<DerivativeCase> {};

TEST_P(ExactDerivatives, MatchFiniteDifferences) {
  const DerivativeCase c = GetParam();
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 10; ++trial) {
    const Ocp ocp = case_ocp(rng, c, 5);
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);

    Eigen::VectorXd g, g_fd, g_only;
    Eigen::MatrixXd H, H_fd;
    const double J = ocp.cost_gradient_hessian(u, g, H);
    const double J_fd = finite_difference_gradient_hessian(ocp, u, 1e-4, g_fd, H_fd);
    const double J_g = ocp.cost_gradient(u, g_only);

    EXPECT_DOUBLE_EQ(J, ocp.cost(u));
    EXPECT_DOUBLE_EQ(J, J_fd);
    EXPECT_DOUBLE_EQ(J, J_g);
    EXPECT_LT((g - g_only).norm(), 1e-12 * g.norm());
    EXPECT_LT((g - g_fd).norm(), 1e-6 * g.norm()) << "trial " << trial;
    EXPECT_LT((H - H_fd).norm(), 1e-5 * H.norm()) << "trial " << trial;
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
  }
}

// The same problem in single precision (BasicOcp<float>): its J, gradient
// and both Hessians agree with double to float's rounding, amplified by the
// cancellation inside the pressure rate (two large flows differenced).
TEST_P(ExactDerivatives, SinglePrecisionAgreesWithDouble) {
  const DerivativeCase c = GetParam();
  std::mt19937 rng(54321);
  for (int trial = 0; trial < 10; ++trial) {
    const Ocp ocp = case_ocp(rng, c, 5);
    const BasicOcp<float> single(ocp.definition());
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
    const Eigen::VectorXf u_f = u.cast<float>();
    for (HessianKind kind : {HessianKind::kExact, HessianKind::kGaussNewton}) {
      if (kind == HessianKind::kGaussNewton && !ocp.is_sum_of_squares()) continue;
      Eigen::VectorXd g;
      Eigen::MatrixXd H;
      Eigen::VectorXf g_f;
      Eigen::MatrixXf H_f;
      const bool exact = kind == HessianKind::kExact;
      const double J =
          exact ? ocp.cost_gradient_hessian(u, g, H) : ocp.cost_gradient_gauss_newton(u, g, H);
      const float J_f = exact ? single.cost_gradient_hessian(u_f, g_f, H_f)
                              : single.cost_gradient_gauss_newton(u_f, g_f, H_f);
      EXPECT_NEAR(J_f, J, 1e-4 * std::abs(J)) << "trial " << trial;
      EXPECT_NEAR(single.cost(u_f), J, 1e-4 * std::abs(J)) << "trial " << trial;
      EXPECT_LT((g_f.cast<double>() - g).norm(), 1e-3 * g.norm()) << "trial " << trial;
      EXPECT_LT((H_f.cast<double>() - H).norm(), 1e-3 * H.norm()) << "trial " << trial;
    }
  }
}

std::vector<DerivativeCase> all_cases() {
  std::vector<DerivativeCase> cases;
  for (Objective o : {Objective::kVelocity, Objective::kTorque}) {
    for (Discretisation d : {Discretisation::kEuler, Discretisation::kHeun, Discretisation::kRk4}) {
      cases.push_back({o, d, PressureTerm::kRate, PressureUnit::kBar});
    }
    cases.push_back({o, Discretisation::kHeun, PressureTerm::kLevel, PressureUnit::kBar});
    cases.push_back({o, Discretisation::kHeun, PressureTerm::kRate, PressureUnit::kPa});
    cases.push_back({o, Discretisation::kHeun, PressureTerm::kRate, PressureUnit::kBar, true});
    cases.push_back({o, Discretisation::kEuler, PressureTerm::kRate, PressureUnit::kBar, true});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllVariants, ExactDerivatives, testing::ValuesIn(all_cases()), case_name);

// The whole horizon differentiated by nested forward-mode AD through the
// templated model (one source for values and derivatives): an independent
// check of the hand-derived step and stage derivatives, to rounding error.
template <int n>
double autodiff_cost_gradient_hessian(const Ocp& ocp, const Eigen::VectorXd& u,
                                      Eigen::VectorXd& gradient, Eigen::MatrixXd& hessian) {
  using Scalar = Dual2<n>;
  const Eigen::Matrix<Scalar, n, 1> U = seed_second_order<n>(Eigen::Matrix<double, n, 1>(u));
  Scalar J(0.0);
  ocp.along_prediction(U.data(), [&](const auto& x, int k) { J += ocp.stage_cost(x, k); });
  ocp.along_increments(U.data(), [&](int a, int, const Scalar& increment) {
    J += ocp.input_rate_weight(a) * increment * increment;
  });
  gradient = gradient_of<n>(J);
  hessian = hessian_of<n>(J);
  return J.value().value();
}

class HandDerivedDerivatives : public testing::TestWithParam<DerivativeCase> {};

TEST_P(HandDerivedDerivatives, MatchAutomaticDifferentiation) {
  const DerivativeCase c = GetParam();
  std::mt19937 rng(777);
  for (int trial = 0; trial < 5; ++trial) {
    const Ocp ocp = case_ocp(rng, c, 3);
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
    Eigen::VectorXd g, g_ad;
    Eigen::MatrixXd H, H_ad;
    const double J = ocp.cost_gradient_hessian(u, g, H);
    const double J_ad = autodiff_cost_gradient_hessian<6>(ocp, u, g_ad, H_ad);
    EXPECT_NEAR(J, J_ad, 1e-12 * std::abs(J_ad));
    EXPECT_LT((g - g_ad).norm(), 1e-10 * g_ad.norm()) << "trial " << trial;
    EXPECT_LT((H - H_ad).norm(), 1e-10 * H_ad.norm()) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, HandDerivedDerivatives, testing::ValuesIn(all_cases()),
                         case_name);

TEST(StepJet, SeedShortcutEqualsTheGeneralChainRule) {
  std::mt19937 rng(3);
  const OcpDefinition d =
      testing_support::random_definition(rng, Objective::kTorque, Discretisation::kHeun, 1);
  const ModelCoefficients c(d.parameters);
  const Input<double> u(0.8, 0.4);
  const auto general = dynamics_jet(c, StepJet<double, true>::seed(d.x0), u, d.exogenous);
  const Displacements<double> at_x0 = displacements(c, d.x0);
  const ModelDerivatives m =
      model_derivatives(c, d.x0, at_x0, d.exogenous.omega_P, d.exogenous.q_U);
  const auto shortcut = dynamics_jet_at_seed<true>(c, d.x0, at_x0, m, u, d.exogenous);
  EXPECT_EQ(shortcut.value, general.value);
  EXPECT_TRUE(shortcut.jacobian.isApprox(general.jacobian, 1e-15));
  EXPECT_TRUE(shortcut.hessian_dp.isApprox(general.hessian_dp, 1e-15));
  EXPECT_TRUE(shortcut.hessian_omega.isApprox(general.hessian_omega, 1e-15));
}

TEST(Ocp, WorkspaceOfAnotherHorizonIsRejected) {
  OcpDefinition d;
  d.reference = Eigen::VectorXd::Constant(5, 50.0);
  const Ocp ocp(d);
  OcpWorkspace workspace(4);
  Eigen::VectorXd g;
  EXPECT_THROW(ocp.cost_gradient(Eigen::VectorXd::Constant(10, 0.5), g, workspace),
               std::invalid_argument);
}

// The input-rate term by hand: N = 2, the state weights off, so J is the
// term alone; its gradient and (constant) Hessian written out.
TEST(Ocp, InputRateTermIsTheWeightedSquaredIncrementsFromThePreviousInput) {
  OcpDefinition d;
  d.horizon = 2;
  d.reference = Eigen::VectorXd::Constant(2, 50.0);
  d.cost.weights = {
      .w1 = 0.0, .w2 = 0.0, .w3 = 0.0, .w4 = 0.0, .p = 0.6, .w_du_M = 3.0, .w_du_P = 5.0};
  d.previous_input << 0.9, 0.2;
  const Ocp ocp(d);
  Eigen::VectorXd u(4);
  u << 0.5, 0.7, 0.1, -0.3;
  // 3 ((0.5 - 0.9)^2 + (0.7 - 0.5)^2) + 5 ((0.1 - 0.2)^2 + (-0.3 - 0.1)^2)
  EXPECT_NEAR(ocp.cost(u), 0.6 + 0.85, 1e-15);
  EXPECT_NEAR(ocp.input_rate_cost(u), 1.45, 1e-15);
  Eigen::VectorXd g;
  Eigen::MatrixXd H, H_gauss_newton;
  EXPECT_NEAR(ocp.cost_gradient_hessian(u, g, H), 1.45, 1e-15);
  Eigen::Vector4d g_hand(6 * -0.4 - 6 * 0.2, 6 * 0.2, 10 * -0.1 - 10 * -0.4, 10 * -0.4);
  Eigen::Matrix4d H_hand;
  H_hand << 12, -6, 0, 0, -6, 6, 0, 0, 0, 0, 20, -10, 0, 0, -10, 10;
  EXPECT_LT((g - g_hand).norm(), 1e-14);
  EXPECT_LT((H - H_hand).norm(), 1e-14);
  ocp.cost_gradient_gauss_newton(u, g, H_gauss_newton);
  EXPECT_LT((H_gauss_newton - H_hand).norm(), 1e-14) << "a quadratic: Gauss-Newton is exact";
  Eigen::Matrix<double, 12, 1> rho;  // 4N stage residuals, all zero, then 2N increments
  ASSERT_EQ(ocp.num_residuals(), 12);
  ocp.residuals(u.data(), rho.data());
  EXPECT_EQ(rho.head<8>().norm(), 0.0);
  EXPECT_NEAR(rho[8], std::sqrt(3.0) * -0.4, 1e-15);
  EXPECT_NEAR(rho[11], std::sqrt(5.0) * -0.4, 1e-15);
}

// With the state weights on too, J is V summed over an independent
// prediction (the integrator of core/discretisation.hpp stepped here by
// hand, RK4) plus the term.
TEST(Ocp, CostIsTheStageCostsOfAnIndependentPredictionPlusTheInputRateTerm) {
  std::mt19937 rng(7);
  OcpDefinition d =
      testing_support::random_definition(rng, Objective::kTorque, Discretisation::kRk4, 4);
  d.cost.weights.w_du_M = 2e7;
  d.cost.weights.w_du_P = 4e7;
  d.previous_input << 0.8, -0.1;
  const Ocp ocp(d);
  const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
  const ModelCoefficients m(d.parameters);
  const double Ts = d.sampling_time_s;
  State<double> x = d.x0;
  Input<double> before = d.previous_input;
  double J = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Input<double> input(u[k], u[4 + k]);
    const auto f = [&](const State<double>& s) { return dynamics(m, s, input, d.exogenous); };
    const State<double> k1 = f(x), k2 = f(x + 0.5 * Ts * k1), k3 = f(x + 0.5 * Ts * k2),
                        k4 = f(x + Ts * k3);
    x += Ts / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    J += hst::stage_cost(d.cost, m, d.exogenous, x, displacements(m, x), d.reference[k]);
    const Input<double> increment = input - before;
    J += 2e7 * increment[0] * increment[0] + 4e7 * increment[1] * increment[1];
    before = input;
  }
  EXPECT_NEAR(ocp.cost(u), J, 1e-12 * J);
}

TEST(Ocp, BoundsFollowEq14Order) {
  OcpDefinition d;
  d.horizon = 3;
  d.reference = Eigen::VectorXd::Constant(3, 50.0);
  const Ocp ocp(d);
  Eigen::VectorXd lower(6), upper(6);
  lower << 0.3, 0.3, 0.3, -1, -1, -1;
  upper.setOnes();
  EXPECT_EQ(ocp.lower_bounds(), lower);
  EXPECT_EQ(ocp.upper_bounds(), upper);
  Eigen::VectorXd u(6);
  u << 0.1, 0.5, 1.5, -2.0, 0.0, 1.0;
  EXPECT_DOUBLE_EQ(ocp.max_bound_violation(u), 1.0);
  EXPECT_EQ(ocp.max_bound_violation(ocp.project(u)), 0.0);
}

TEST(Ocp, ProjectedGradientVanishesWhereTheGradientPushesOutward) {
  OcpDefinition d;
  d.horizon = 1;
  d.reference = Eigen::VectorXd::Constant(1, 50.0);
  const Ocp ocp(d);
  const Eigen::VectorXd u = Eigen::Vector2d(1.0, -1.0);  // both on bounds
  EXPECT_EQ(ocp.projected_gradient_norm(u, Eigen::Vector2d(-3.0, 5.0)), 0.0);
  EXPECT_DOUBLE_EQ(ocp.projected_gradient_norm(u, Eigen::Vector2d(0.25, 0.0)), 0.25);
}

// The Gauss-Newton Hessian is 2 R^T R, R the Jacobian of the residuals rho
// (J = |rho|^2), here by forward AD through the templated model; it is
// positive semidefinite, and its gradient is the exact one.
class GaussNewtonHessian : public testing::TestWithParam<DerivativeCase> {};

TEST_P(GaussNewtonHessian, IsTwiceTheGramMatrixOfTheResidualJacobian) {
  constexpr int n = 6;  // N = 3
  using Scalar = Dual1<n>;
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 5; ++trial) {
    const Ocp ocp = case_ocp(rng, GetParam(), n / 2);
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
    Eigen::VectorXd g, g_exact;
    Eigen::MatrixXd H, H_exact;
    const double J = ocp.cost_gradient_gauss_newton(u, g, H);
    ocp.cost_gradient_hessian(u, g_exact, H_exact);

    const Eigen::Matrix<Scalar, n, 1> U = seed_first_order<n>(Eigen::Matrix<double, n, 1>(u));
    const int m = ocp.num_residuals();
    EXPECT_EQ(m, (GetParam().input_rate ? 3 : 2) * n);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> rho(m);
    ocp.residuals(U.data(), rho.data());
    Eigen::VectorXd r(m);
    Eigen::MatrixXd R(m, n);
    for (int i = 0; i < m; ++i) {
      r[i] = rho[i].value();
      R.row(i) = rho[i].derivatives().transpose();
    }
    EXPECT_NEAR(r.squaredNorm(), J, 1e-12 * J);
    EXPECT_DOUBLE_EQ(J, ocp.cost(u));
    EXPECT_LT((g - g_exact).norm(), 1e-12 * g.norm());
    EXPECT_LT((g - 2.0 * R.transpose() * r).norm(), 1e-10 * g.norm()) << "trial " << trial;
    const Eigen::MatrixXd gram = 2.0 * R.transpose() * R;
    EXPECT_LT((H - gram).norm(), 1e-10 * gram.norm()) << "trial " << trial;
    EXPECT_GT((H - H_exact).norm(), 1e-6 * H_exact.norm()) << "the residuals' curvature counts";
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(),
              -1e-12 * H.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, GaussNewtonHessian, testing::ValuesIn(all_cases()),
                         case_name);

TEST(Ocp, RejectsInconsistentDefinitions) {
  OcpDefinition d;
  d.horizon = 5;
  d.reference = Eigen::VectorXd::Constant(4, 50.0);
  EXPECT_THROW(Ocp{d}, std::invalid_argument);
  d.horizon = 0;
  d.reference.resize(0);
  EXPECT_THROW(Ocp{d}, std::invalid_argument);
  d.horizon = 1;
  d.reference = Eigen::VectorXd::Constant(1, std::nan(""));
  EXPECT_THROW(Ocp{d}, std::invalid_argument);
}

TEST(Ocp, GaussNewtonNeedsASumOfSquares) {
  OcpDefinition d;
  d.horizon = 1;
  d.reference = Eigen::VectorXd::Constant(1, 50.0);
  d.cost.weights.w3 = -1.0;  // negative curvature, as the safeguard tests build it
  const Ocp ocp(d);
  EXPECT_FALSE(ocp.is_sum_of_squares());
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  EXPECT_THROW(ocp.cost_gradient_gauss_newton(Eigen::VectorXd::Constant(2, 0.5), g, H),
               std::invalid_argument);
}

}  // namespace
}  // namespace hst
