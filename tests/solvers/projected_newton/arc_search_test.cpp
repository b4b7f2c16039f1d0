// projected_newton's globalisation (arc_search.hpp): the full
// Newton step is accepted, a step too long is shortened until J falls by
// the Armijo fraction of the first-order decrease along the projection arc,
// an ascent direction only where the step is lost in rounding, and the
// chord and stall rules.
#include "solvers/projected_newton/arc_search.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "../../core/random_instances.hpp"

namespace hst::projected_newton {
namespace {

using Search = ArcSearch<double, Eigen::Dynamic>;
using Vec = Vector<double, Eigen::Dynamic>;

struct Fixture {
  std::mt19937 rng{23};
  Ocp ocp{testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                      Discretisation::kHeun, 5)};
  Vec u = testing_support::random_interior_point(rng, ocp);
  Vec g{10};
  double J = 0.0;
  Eigen::MatrixXd H{10, 10};
  Fixture() {
    Eigen::VectorXd gradient(10);
    J = ocp.cost_gradient_gauss_newton(u, gradient, H);
    g = gradient;
  }
  double search(Search& arc, const Vec& d, int& evaluations) {
    arc.full_step(ocp, u, d);
    SolveResult counts;
    Evaluator<double, Eigen::Dynamic> evaluator(ocp.horizon());
    evaluator.start(ocp, counts);
    const auto full = [&](const Vec& at) { return ocp.cost(at); };
    const bool found = arc.search(evaluator, J, u, g, d, full);
    evaluations += counts.cost_evaluations;
    return found ? arc.alpha() : -1.0;
  }
};

TEST(ArcSearch, AcceptsNewtonStepsAndShortensLongOnes) {
  Fixture f;
  Search arc(10, 1e-4, 0.5);
  // A short Newton step (a tenth of it, inside the box): accepted whole.
  const Vec newton = -0.1 * Vec(f.H.ldlt().solve(Eigen::VectorXd(f.g)));
  int evaluations = 0;
  EXPECT_EQ(f.search(arc, newton, evaluations), 1.0);
  EXPECT_EQ(evaluations, 0);  // the full step is the caller's evaluation
  EXPECT_LT(arc.cost(), f.J);

  // Along the steepest descent direction, far past the box: shortened, and
  // the accepted point satisfies the Armijo condition on the arc.
  const Vec steep = -1e3 * f.g / f.g.norm();
  const double alpha = f.search(arc, steep, evaluations);
  ASSERT_GT(alpha, 0.0);
  EXPECT_LT(alpha, 1.0);
  EXPECT_GT(evaluations, 0);
  const Vec& at = arc.point();
  EXPECT_EQ(at,
            (f.u + alpha * steep).cwiseMax(f.ocp.lower_bounds()).cwiseMin(f.ocp.upper_bounds()));
  EXPECT_LE(arc.cost(), f.J - 1e-4 * f.g.dot(f.u - at));
  EXPECT_EQ(arc.cost(), f.ocp.cost(at));
}

// Rounding in J is allowed for, so a step that no longer moves u beyond
// rounding passes; the iteration's stall rule and check take it from there.
TEST(ArcSearch, AcceptsAnAscentDirectionOnlyWhereTheStepIsLostInRounding) {
  Fixture f;
  Search arc(10, 1e-4, 0.5);
  int evaluations = 0;
  const double alpha = f.search(arc, Vec(f.g / f.g.norm()), evaluations);
  ASSERT_GT(alpha, 0.0);
  EXPECT_LT(alpha, 1e-12);
  EXPECT_LE(arc.cost() - f.J, 16.0 * std::numeric_limits<double>::epsilon() * f.J);
}

TEST(ArcSearch, ChordAndStallRules) {
  Fixture f;
  Search arc(10, 1e-4, 0.5);
  arc.restart();
  EXPECT_TRUE(arc.chord_next(false, true, 1e-4));  // a short first step
  int evaluations = 0;
  const Vec tiny = -1e-20 * f.g / f.g.norm();  // lost in rounding: J as it was
  ASSERT_EQ(f.search(arc, tiny, evaluations), 1.0);
  EXPECT_FALSE(arc.stalled_after_step(f.J, 1e-2, true));
  EXPECT_TRUE(arc.chord_next(false, true, 1e-4));           // short and contracting
  EXPECT_FALSE(arc.chord_next(true, true, 1e-4));           // regularised
  EXPECT_FALSE(arc.chord_next(false, false, 1e-4));         // a face step
  EXPECT_FALSE(arc.chord_next(false, true, 2e-3));          // long
  EXPECT_TRUE(arc.stalled_after_step(f.J, 1e-12, true));    // twice within rounding
  EXPECT_FALSE(arc.stalled_after_step(f.J, 1e-12, false));  // H from the previous point
}

}  // namespace
}  // namespace hst::projected_newton
