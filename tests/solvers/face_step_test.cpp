// projected_newton's model and face step (solvers/face_step.hpp): the dense
// Cholesky and the Riccati recursion solve the same face problem, the
// safeguard's tau makes an indefinite face positive definite and is the
// first of its sequence that does, a face bordered by bounds held after the
// Riccati factorisation solves as if factorised, and a chord evaluation
// keeps the model.
#include "solvers/face_step.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "../core/random_instances.hpp"

namespace hst {
namespace {

using Step = FaceStep<Eigen::Dynamic>;

// Every third input held; `free` lists the others.
void every_third_held(int n, Step::Indices& held, Step::Indices& free, int& free_count) {
  held.setZero(n);
  free.resize(n);
  free_count = 0;
  for (int i = 0; i < n; ++i) {
    held[i] = i % 3 == 0;
    if (!held[i]) free[free_count++] = i;
  }
}

Eigen::MatrixXd reduced(const Eigen::MatrixXd& H, const Step::Indices& free, int free_count) {
  Eigen::MatrixXd H_FF(free_count, free_count);
  for (int a = 0; a < free_count; ++a) {
    for (int b = 0; b < free_count; ++b) H_FF(a, b) = H(free[a], free[b]);
  }
  return H_FF;
}

double least_eigenvalue(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().minCoeff();
}

TEST(FaceStep, DenseAndRiccatiSolveTheSameFaceProblem) {
  std::mt19937 rng(7);
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    const Ocp ocp(
        testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 12));
    const int n = ocp.num_variables();
    const Step::Vector u = testing_support::random_interior_point(rng, ocp);
    Step dense(ocp.horizon(), false), riccati(ocp.horizon(), true);
    Step::Vector g_dense(n), g_riccati(n);
    const double J = dense.evaluate(ocp, u, g_dense, true, HessianKind::kGaussNewton);
    EXPECT_NEAR(riccati.evaluate(ocp, u, g_riccati, true, HessianKind::kGaussNewton), J, 1e-14 * J);
    EXPECT_TRUE(dense.is_finite() && riccati.is_finite());
    Step::Indices held, free;
    int free_count = 0;
    every_third_held(n, held, free, free_count);
    // The Gauss-Newton Hessian is positive semidefinite: no tau needed.
    ASSERT_EQ(dense.regularise(held, free, free_count), 0.0);
    ASSERT_EQ(riccati.regularise(held, free, free_count), 0.0);
    Step::Vector p_dense = Step::Vector::Random(n), p_riccati = p_dense;
    const Step::Vector rhs = p_dense.head(free_count);
    dense.solve(free, free_count, p_dense);
    riccati.solve(free, free_count, p_riccati);
    EXPECT_LT((p_dense - p_riccati).head(free_count).norm(),
              1e-8 * p_dense.head(free_count).norm());

    Eigen::MatrixXd H(n, n);
    Eigen::VectorXd g(n);
    ocp.cost_gradient_gauss_newton(u, g, H);
    const Eigen::VectorXd residual = reduced(H, free, free_count) * p_dense.head(free_count) - rhs;
    EXPECT_LT(residual.norm(), 1e-8 * rhs.norm());
    Step::Vector v = Step::Vector::Random(n), Hv(n);
    riccati.multiply(v, Hv);
    EXPECT_LT((Hv - H * v).norm(), 1e-10 * (H * v).norm());
  }
}

// Held inputs added after the factorisation, late in the horizon, are a
// border (face_border.hpp); releasing one of them keeps the rest, releasing
// an input of the factors' face factorises again. Each face's step is the
// dense Cholesky's.
TEST(FaceStep, ABorderedFaceSolvesAsIfFactorisedOnIt) {
  std::mt19937 rng(13);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kTorque,
                                                            Discretisation::kHeun, 12));
  const int n = ocp.num_variables(), N = ocp.horizon();
  const Step::Vector u = testing_support::random_interior_point(rng, ocp);
  Step dense(N, false), riccati(N, true);
  Step::Vector g(n);
  dense.evaluate(ocp, u, g, true, HessianKind::kGaussNewton);
  riccati.evaluate(ocp, u, g, true, HessianKind::kGaussNewton);
  Step::Indices held, free;
  int free_count = 0;
  every_third_held(n, held, free, free_count);
  ASSERT_EQ(dense.regularise(held, free, free_count), 0.0);
  ASSERT_EQ(riccati.regularise(held, free, free_count), 0.0);
  struct Change {
    int input;
    int held;
    int bordered;  // after the change
  };
  // Inputs 10 and 11 are u_M at stages 11 and 12, 2N - 1 is u_P at stage 12.
  for (const Change change : {Change{N - 1, 1, 1}, Change{2 * N - 1, 1, 2}, Change{N - 2, 1, 3},
                              Change{N - 1, 0, 2}, Change{0, 0, 0}}) {
    held[change.input] = change.held;
    free_count = 0;
    for (int i = 0; i < n; ++i) {
      if (!held[i]) free[free_count++] = i;
    }
    ASSERT_TRUE(dense.factorise(held, free, free_count, 0.0));
    ASSERT_TRUE(riccati.factorise(held, free, free_count, 0.0));
    EXPECT_EQ(riccati.bordered(), change.bordered) << "input " << change.input;
    Step::Vector p_dense = Step::Vector::Random(n), p_riccati = p_dense;
    dense.solve(free, free_count, p_dense);
    riccati.solve(free, free_count, p_riccati);
    EXPECT_LT((p_dense - p_riccati).head(free_count).norm(), 1e-8 * p_dense.head(free_count).norm())
        << "input " << change.input;
  }
}

// The exact Hessian away from the optimum is indefinite on some faces.
TEST(FaceStep, RegularisationMakesAnIndefiniteFacePositiveDefinite) {
  std::mt19937 rng(11);
  int indefinite = 0;
  for (int trial = 0; trial < 20 && indefinite < 3; ++trial) {
    const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                              Discretisation::kHeun, 5));
    const int n = ocp.num_variables();
    Eigen::MatrixXd H(n, n);
    Eigen::VectorXd g(n);
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
    ocp.cost_gradient_hessian(u, g, H);
    Step::Indices held, free;
    int free_count = 0;
    every_third_held(n, held, free, free_count);
    const Eigen::MatrixXd H_FF = reduced(H, free, free_count);
    if (least_eigenvalue(H_FF) >= 0.0) continue;
    ++indefinite;
    for (const bool structured : {false, true}) {
      Step step(ocp.horizon(), structured);
      Step::Vector g_step(n);
      step.evaluate(ocp, u, g_step, true, HessianKind::kExact);
      const double tau = step.regularise(held, free, free_count);
      ASSERT_GT(tau, 0.0);
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(free_count, free_count);
      EXPECT_GT(least_eigenvalue(H_FF + tau * I), 0.0) << "structured " << structured;
      // The sequence grows by 4 at most: a quarter of tau was not enough
      // (up to rounding at the boundary).
      EXPECT_LT(least_eigenvalue(H_FF + 0.25 * tau * I), 1e-9 * H_FF.norm());
    }
  }
  EXPECT_EQ(indefinite, 3) << "too few indefinite faces to test";
}

TEST(FaceStep, AnEvaluationWithoutTheHessianKeepsTheModel) {
  std::mt19937 rng(3);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                            Discretisation::kHeun, 12));
  const int n = ocp.num_variables();
  for (const bool structured : {false, true}) {
    Step step(ocp.horizon(), structured);
    const Step::Vector u1 = testing_support::random_interior_point(rng, ocp);
    const Step::Vector u2 = testing_support::random_interior_point(rng, ocp);
    Step::Vector g(n), v = Step::Vector::Random(n), before(n), after(n);
    step.evaluate(ocp, u1, g, true, HessianKind::kGaussNewton);
    step.multiply(v, before);
    const double J2 = step.evaluate(ocp, u2, g, false, HessianKind::kGaussNewton);
    EXPECT_EQ(J2, ocp.cost(u2));
    step.multiply(v, after);
    EXPECT_EQ(before, after) << "structured " << structured;
  }
}

TEST(FaceStep, ANonFiniteModelIsReported) {
  std::mt19937 rng(5);
  OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                Discretisation::kHeun, 12);
  const Ocp ocp(d);
  const int n = ocp.num_variables();
  Step::Vector u = testing_support::random_interior_point(rng, ocp);
  u[3] = std::numeric_limits<double>::quiet_NaN();
  for (const bool structured : {false, true}) {
    Step step(ocp.horizon(), structured);
    Step::Vector g(n);
    step.evaluate(ocp, u, g, true, HessianKind::kGaussNewton);
    EXPECT_FALSE(step.is_finite()) << "structured " << structured;
  }
}

}  // namespace
}  // namespace hst
