// Exact gradient and Hessian of J against central finite differences, at
// random interior points, for both objectives, all three discretisations and
// the cost variants; plus the OCP's own checks of its definition.
#include <gtest/gtest.h>

#include <random>

#include "core/ocp.hpp"
#include "random_instances.hpp"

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

class ExactDerivatives : public testing::TestWithParam<DerivativeCase> {};

TEST_P(ExactDerivatives, MatchFiniteDifferences) {
  const DerivativeCase c = GetParam();
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 10; ++trial) {
    OcpDefinition d = testing_support::random_definition(rng, c.objective, c.discretisation, 5);
    d.cost.pressure_term = c.pressure_term;
    d.cost.pressure_unit = c.pressure_unit;
    const Ocp ocp(d);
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

}  // namespace
}  // namespace hst
