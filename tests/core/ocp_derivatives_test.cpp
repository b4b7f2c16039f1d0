// Exact gradient and Hessian of J against central finite differences, at
// random interior points, for both objectives, all three discretisations and
// the cost variants; the Gauss-Newton Hessian against the residuals'
// Jacobian; plus the OCP's own checks of its definition.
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
};

void PrintTo(const DerivativeCase& value, std::ostream* out) {
  *out << to_string(value.objective) << "/" << to_string(value.discretisation) << "/"
       << to_string(value.pressure_term) << "/" << to_string(value.pressure_unit);
}

std::string case_name(const testing::TestParamInfo<DerivativeCase>& info) {
  const DerivativeCase& c = info.param;
  return std::string(to_string(c.objective)) + "_" + std::string(to_string(c.discretisation)) +
         "_" + std::string(to_string(c.pressure_term)) + "_" +
         std::string(to_string(c.pressure_unit));
}

// A random instance of the case's variant.
Ocp case_ocp(std::mt19937& rng, const DerivativeCase& c, int horizon) {
  OcpDefinition d = testing_support::random_definition(rng, c.objective, c.discretisation, horizon);
  d.cost.pressure_term = c.pressure_term;
  d.cost.pressure_unit = c.pressure_unit;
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

std::vector<DerivativeCase> all_cases() {
  std::vector<DerivativeCase> cases;
  for (Objective o : {Objective::kVelocity, Objective::kTorque}) {
    for (Discretisation d : {Discretisation::kEuler, Discretisation::kHeun, Discretisation::kRk4}) {
      cases.push_back({o, d, PressureTerm::kRate, PressureUnit::kBar});
    }
    cases.push_back({o, Discretisation::kHeun, PressureTerm::kLevel, PressureUnit::kBar});
    cases.push_back({o, Discretisation::kHeun, PressureTerm::kRate, PressureUnit::kPa});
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
  const auto general = dynamics_jet(c, StepJet<true>::seed(d.x0), u, d.exogenous);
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

TEST(Ocp, CostIsTheSumOfStageCostsAlongThePrediction) {
  std::mt19937 rng(7);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kTorque, Discretisation::kRk4, 4));
  const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
  const std::vector<State<double>> x = ocp.predict(u);
  double J = 0.0;
  for (int k = 1; k <= 4; ++k) J += ocp.stage_cost(ocp.point(x[k - 1]), k);
  EXPECT_DOUBLE_EQ(J, ocp.cost(u));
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
    Eigen::Matrix<Scalar, 2 * n, 1> rho;
    ocp.residuals(U.data(), rho.data());
    Eigen::VectorXd r(2 * n);
    Eigen::MatrixXd R(2 * n, n);
    for (int i = 0; i < 2 * n; ++i) {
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
