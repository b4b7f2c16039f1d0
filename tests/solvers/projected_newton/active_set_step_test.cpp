// projected_newton's step over the box (active_set_step.hpp): the box
// minimiser satisfies the quadratic program's optimality conditions, on the
// dense and the Riccati step, from a cold start where many bounds are
// active; the face step alone and the budget of face changes give the
// epsilon-active face's Newton step; every step is a descent direction.
#include "solvers/projected_newton/active_set_step.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../../core/random_instances.hpp"
#include "solvers/projected_newton/dense_face_solver.hpp"
#include "solvers/projected_newton/riccati_face_solver.hpp"

namespace hst::projected_newton {
namespace {

using Step = ActiveSetStep<double, Eigen::Dynamic>;
using Vec = Vector<double, Eigen::Dynamic>;

struct Point {
  Ocp ocp;
  Vec u, g;
};

// A face solver with the model at p (the Gauss-Newton Hessian), g set.
std::unique_ptr<FaceSolver<double, Eigen::Dynamic>> model_at(Point& p, bool structured) {
  std::unique_ptr<FaceSolver<double, Eigen::Dynamic>> solver;
  if (structured) {
    solver = std::make_unique<RiccatiFaceSolver<double, Eigen::Dynamic>>(p.ocp.horizon());
  } else {
    solver = std::make_unique<DenseFaceSolver<double, Eigen::Dynamic>>(p.ocp.num_variables());
  }
  SolveResult counts;
  Evaluator<double, Eigen::Dynamic> evaluator(p.ocp.horizon());
  evaluator.start(p.ocp, counts);
  solver->evaluate_model(evaluator, p.u, p.g, HessianKind::kGaussNewton);
  return solver;
}

// From the projected zero input (every u_M at its lower bound), as a cold
// start, at N = 20; or from a random interior point.
Point make_point(std::mt19937& rng, bool cold) {
  Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                      Discretisation::kHeun, 20));
  Vec u = cold ? Vec(ocp.project(Eigen::VectorXd::Zero(40)))
               : Vec(testing_support::random_interior_point(rng, ocp));
  return {std::move(ocp), u, Vec(40)};
}

// The box QP min g.d + d.(H + tau I) d / 2, l <= u + d <= up: at d its
// gradient r vanishes where u + d is inside, and points into the box where
// it is at a bound (its multiplier has the right sign).
void expect_box_minimiser(const Point& p, const Step& step, double tau, double scale) {
  const Eigen::VectorXd& lower = p.ocp.lower_bounds();
  const Eigen::VectorXd& upper = p.ocp.upper_bounds();
  int at_bounds = 0;
  for (int i = 0; i < p.u.size(); ++i) {
    const double x = p.u[i] + step.d()[i];
    const double r = p.g[i] + step.Hd()[i] + tau * step.d()[i];
    ASSERT_GE(x, lower[i] - 1e-14);
    ASSERT_LE(x, upper[i] + 1e-14);
    if (x <= lower[i]) {
      EXPECT_GE(r, -1e-9 * scale) << i;
      ++at_bounds;
    } else if (x >= upper[i]) {
      EXPECT_LE(r, 1e-9 * scale) << i;
      ++at_bounds;
    } else {
      EXPECT_NEAR(r, 0.0, 1e-7 * scale) << i;
    }
  }
  EXPECT_GT(at_bounds, 0);
}

// Where the loop ends before its 2n + 1 changes (from a random interior
// point the unconstrained Newton step can leave the box in most inputs, and
// the loop then runs out: 2 of 8 runs here, on one interior point; the
// search phase's budget stops far earlier).
TEST(ActiveSetStep, FindsTheBoxMinimiserOfTheModel) {
  std::mt19937 rng(17);
  int minimisers = 0;
  for (const bool cold : {true, false, true, false}) {
    Point p = make_point(rng, cold);
    for (const bool structured : {false, true}) {
      SCOPED_TRACE(std::string(cold ? "cold" : "interior") +
                   (structured ? ", Riccati" : ", dense"));
      const auto model = model_at(p, structured);
      Step step(p.u.size());
      const Box<double> box{p.ocp.lower_bounds(), p.ocp.upper_bounds()};
      step.hold_epsilon_active(p.u, p.g, box, 1e-4);
      const std::optional<BoxStep<double>> found = step.find(p.u, p.g, box, *model, {false, 1000});
      ASSERT_TRUE(found.has_value());
      ASSERT_EQ(found->tau, 0.0);
      EXPECT_TRUE(found->to_minimiser());
      EXPECT_LT(p.g.dot(step.d()), 0.0);
      if (found->face_changes == 2 * p.u.size()) continue;
      expect_box_minimiser(p, step, found->tau, p.g.cwiseAbs().maxCoeff());
      ++minimisers;
    }
  }
  EXPECT_EQ(minimisers, 6);
}

// The face step: held variables at their bounds, the free ones at the
// minimiser of the model on that face, unclipped; what the budget's end
// returns too.
TEST(ActiveSetStep, TheFaceStepIsTheNewtonStepOnTheEpsilonActiveFace) {
  std::mt19937 rng(19);
  Point p = make_point(rng, true);
  const int n = p.u.size();
  const auto model = model_at(p, true);
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd g(n);
  p.ocp.cost_gradient_gauss_newton(p.u, g, H);
  const Box<double> box{p.ocp.lower_bounds(), p.ocp.upper_bounds()};
  Step face_only(n), budget(n);
  face_only.hold_epsilon_active(p.u, p.g, box, 1e-4);
  const std::optional<BoxStep<double>> alone = face_only.find(p.u, p.g, box, *model, {true, 1000});
  budget.hold_epsilon_active(p.u, p.g, box, 1e-4);
  const std::optional<BoxStep<double>> out_of_budget =
      budget.find(p.u, p.g, box, *model, {false, 1});
  ASSERT_TRUE(alone && out_of_budget);
  EXPECT_TRUE(alone->face_step);
  ASSERT_TRUE(out_of_budget->face_step) << "the cold start needs more than one face change";
  EXPECT_EQ(face_only.d(), budget.d());

  const Eigen::VectorXd d = face_only.d();
  const Eigen::VectorXd r = g + H * d;
  int outside = 0;
  for (int i = 0; i < n; ++i) {
    const bool held = (p.u[i] <= box.lower[i] + 1e-4 && g[i] > 0.0) ||
                      (p.u[i] >= box.upper[i] - 1e-4 && g[i] < 0.0);
    if (held) {
      EXPECT_EQ(p.u[i] + d[i], g[i] > 0.0 ? box.lower[i] : box.upper[i]);
    } else {
      EXPECT_NEAR(r[i], 0.0, 1e-7 * g.cwiseAbs().maxCoeff()) << i;
      outside += p.u[i] + d[i] < box.lower[i] || p.u[i] + d[i] > box.upper[i];
    }
  }
  EXPECT_GT(outside, 1) << "the step should leave the box: the search projects it";
  EXPECT_LT(g.dot(d), 0.0);
}

}  // namespace
}  // namespace hst::projected_newton
