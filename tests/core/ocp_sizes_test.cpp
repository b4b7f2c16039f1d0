// Every entry point of the Ocp that takes the inputs U refuses a U of the
// wrong size instead of reading past it.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "core/ocp.hpp"
#include "tests/core/random_instances.hpp"

namespace hst {
namespace {

TEST(OcpSizes, EveryEntryPointRefusesInputsOfTheWrongSize) {
  std::mt19937 rng(2);
  const Ocp ocp(
      testing_support::random_definition(rng, Objective::kVelocity, Discretisation::kHeun, 5));
  OcpWorkspace workspace(5);
  int checked = 0;
  for (const int size : {0, 9, 11}) {
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(size, 0.5);
    Eigen::VectorXd g(10), g_any;
    Eigen::MatrixXd H(10, 10), H_any;
    EXPECT_THROW(ocp.cost(u), std::invalid_argument);
    EXPECT_THROW(ocp.predict(u), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient(u, g, workspace), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient(u, g_any), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient_hessian(u, g, H, workspace), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient_hessian(u, g_any, H_any), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient_gauss_newton(u, g, H, workspace), std::invalid_argument);
    EXPECT_THROW(ocp.cost_gradient_stage_hessians(u, g, HessianKind::kExact, workspace),
                 std::invalid_argument);
    EXPECT_THROW(ocp.stability_criterion(u, 50.0), std::invalid_argument);
    EXPECT_THROW(ocp.project(u), std::invalid_argument);
    EXPECT_THROW(ocp.max_bound_violation(u), std::invalid_argument);
    EXPECT_THROW(ocp.projected_gradient_norm(u, g), std::invalid_argument);
    checked += 12;
  }
  EXPECT_EQ(checked, 36);
  const Eigen::VectorXd right = Eigen::VectorXd::Constant(10, 0.5);
  EXPECT_THROW(ocp.projected_gradient_norm(right, Eigen::VectorXd(9)), std::invalid_argument);
  EXPECT_NO_THROW(ocp.cost(right));
}

}  // namespace
}  // namespace hst
