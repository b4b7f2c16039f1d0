// The verification of a `converged` claim fails closed: a point where J or
// its derivatives are not finite is never verified, and a claim that the
// arcs refute is refuted; a true minimum stands.
#include "solvers/convergence_check.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "experiments/best_known.hpp"
#include "tests/core/random_instances.hpp"

namespace hst {
namespace {

Ocp instance() {
  std::mt19937 rng(11);
  return Ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                         Discretisation::kHeun, 5));
}

TEST(ConvergenceCheck, ANonFiniteCostGradientOrPointIsNeverVerified) {
  const Ocp ocp = instance();
  BestKnownSearch search;
  const BestKnown best = search.find(ocp);
  ASSERT_TRUE(best.result.has_value());
  const Eigen::VectorXd& u = best.result->u;
  Eigen::VectorXd g;
  const double J = ocp.cost_gradient(u, g);
  EXPECT_TRUE(verify_stationarity(ocp, u, g, J).verified()) << "the optimum stands";

  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd bad_gradient = g;
  bad_gradient[3] = nan;
  EXPECT_FALSE(verify_stationarity(ocp, u, bad_gradient, J).verified()) << "a NaN gradient";
  bad_gradient[3] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(verify_stationarity(ocp, u, bad_gradient, J).verified()) << "an infinite one";
  EXPECT_FALSE(verify_stationarity(ocp, u, g, nan).verified()) << "a NaN cost";
  Eigen::VectorXd bad_point = u;
  bad_point[0] = nan;
  EXPECT_FALSE(verify_stationarity(ocp, bad_point, g, J).verified()) << "a NaN point";
  EXPECT_FALSE(verify_stationarity(ocp, u, Eigen::VectorXd(g.head(3)), J).verified())
      << "a gradient of 3";
}

TEST(ConvergenceCheck, AClaimAwayFromTheOptimumIsRefuted) {
  const Ocp ocp = instance();
  const Eigen::VectorXd u = ocp.project(Eigen::VectorXd::Constant(ocp.num_variables(), 0.5));
  Eigen::VectorXd g;
  const double J = ocp.cost_gradient(u, g);
  const VerificationResult check = verify_stationarity(ocp, u, g, J);
  EXPECT_FALSE(check.verified());
  EXPECT_LT(ocp.cost(check.best_point), J);
}

// With dynamic storage the check decomposes the reduced Hessian without
// allocating (the held variables decoupled, not cut out): it finds what the
// fixed-capacity check finds, at points with variables held at a bound and
// with none, on the optimum and off it.
TEST(ConvergenceCheck, DynamicStorageFindsWhatFixedCapacityFinds) {
  const Ocp ocp = instance();
  BestKnownSearch search;
  const BestKnown best = search.find(ocp);
  ASSERT_TRUE(best.result.has_value());
  const Eigen::VectorXd middle = (ocp.lower_bounds() + ocp.upper_bounds()) / 2;
  int held = 0;
  const Eigen::VectorXd between = (best.result->u + middle) / 2;
  for (const Eigen::VectorXd* point : {&best.result->u, &middle, &between}) {
    const Eigen::VectorXd& u = *point;
    Eigen::VectorXd g;
    const double J = ocp.cost_gradient(u, g);
    StationarityCheck<double> dynamic(ocp.horizon());
    StationarityCheck<double, 10> fixed(ocp.horizon());
    const CheckOutcome<double> a = dynamic.verify(ocp, u, g, J, kVerifiedDecrease);
    const CheckOutcome<double> b = fixed.verify(ocp, u, g, J, kVerifiedDecrease);
    EXPECT_EQ(a.verified(), b.verified());
    EXPECT_NEAR(a.relative_decrease, b.relative_decrease, 1e-12 + 1e-9 * b.relative_decrease);
    // The same steps on storage laid out otherwise: the same point.
    EXPECT_EQ((dynamic.best_point() - fixed.best_point()).cwiseAbs().maxCoeff(), 0.0);
    held += ((u.array() == ocp.lower_bounds().array()) || (u.array() == ocp.upper_bounds().array()))
                .count();
  }
  EXPECT_GT(held, 0) << "no point with a variable held: the decoupling is untested";
}

}  // namespace
}  // namespace hst
