// projected_newton's face solvers (solvers/projected_newton/face_solver.hpp):
// the dense Cholesky and the Riccati recursion solve the same face problem, the
// safeguard's tau makes an indefinite face positive definite and is the
// first of its sequence that does, a face bordered by bounds held after the
// Riccati factorisation solves as if factorised, and a chord evaluation
// keeps the model.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>
#include <random>

#include "../../core/random_instances.hpp"
#include "solvers/projected_newton/dense_face_solver.hpp"
#include "solvers/projected_newton/riccati_face_solver.hpp"

namespace hst::projected_newton {
namespace {

constexpr int kDynamic = Eigen::Dynamic;
using Vec = Vector<double, kDynamic>;
using Held = Face<kDynamic>;

// The two face solvers of one horizon, and an evaluator for them.
struct Solvers {
  explicit Solvers(const Ocp& ocp)
      : evaluator(ocp.horizon()), dense(ocp.num_variables()), riccati(ocp.horizon()) {
    evaluator.start(ocp, counts);
  }
  FaceSolver<double, kDynamic>& operator[](bool structured) {
    return structured ? static_cast<FaceSolver<double, kDynamic>&>(riccati) : dense;
  }
  SolveResult counts;
  Evaluator<double, kDynamic> evaluator;
  DenseFaceSolver<double, kDynamic> dense;
  RiccatiFaceSolver<double, kDynamic> riccati;
};

// Every third input held.
Held every_third_held(int n) {
  Held face(n);
  for (int i = 0; i < n; ++i) face.held[i] = i % 3 == 0;
  face.list_free();
  return face;
}

Eigen::MatrixXd reduced(const Eigen::MatrixXd& H, const Held& face) {
  Eigen::MatrixXd H_FF(face.free_count, face.free_count);
  for (int a = 0; a < face.free_count; ++a) {
    for (int b = 0; b < face.free_count; ++b) H_FF(a, b) = H(face.free[a], face.free[b]);
  }
  return H_FF;
}

double least_eigenvalue(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().minCoeff();
}

TEST(FaceSolver, DenseAndRiccatiSolveTheSameFaceProblem) {
  std::mt19937 rng(7);
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    const Ocp ocp(
        testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 12));
    const int n = ocp.num_variables();
    const Vec u = testing_support::random_interior_point(rng, ocp);
    Solvers solvers(ocp);
    Vec g_dense(n), g_riccati(n);
    const double J =
        solvers.dense.evaluate_model(solvers.evaluator, u, g_dense, HessianKind::kGaussNewton);
    EXPECT_NEAR(
        solvers.riccati.evaluate_model(solvers.evaluator, u, g_riccati, HessianKind::kGaussNewton),
        J, 1e-14 * J);
    EXPECT_TRUE(solvers.dense.is_finite() && solvers.riccati.is_finite());
    EXPECT_EQ(solvers.counts.hessian_evaluations, 2);
    const Held face = every_third_held(n);
    // The Gauss-Newton Hessian is positive semidefinite: no tau needed.
    ASSERT_EQ(solvers.dense.regularise(face), 0.0);
    ASSERT_EQ(solvers.riccati.regularise(face), 0.0);
    Vec p_dense = Vec::Random(n), p_riccati = p_dense;
    const Vec rhs = p_dense.head(face.free_count);
    solvers.dense.solve(face, p_dense);
    solvers.riccati.solve(face, p_riccati);
    EXPECT_LT((p_dense - p_riccati).head(face.free_count).norm(),
              1e-8 * p_dense.head(face.free_count).norm());

    Eigen::MatrixXd H(n, n);
    Eigen::VectorXd g(n);
    ocp.cost_gradient_gauss_newton(u, g, H);
    const Eigen::VectorXd residual = reduced(H, face) * p_dense.head(face.free_count) - rhs;
    EXPECT_LT(residual.norm(), 1e-8 * rhs.norm());
    Vec v = Vec::Random(n), Hv(n);
    solvers.riccati.multiply(v, Hv);
    EXPECT_LT((Hv - H * v).norm(), 1e-10 * (H * v).norm());
  }
}

// Held inputs added after the factorisation, late in the horizon, are a
// border (face_border.hpp); releasing one of them keeps the rest, releasing
// an input of the factors' face factorises again. Each face's step is the
// dense Cholesky's.
TEST(FaceSolver, ABorderedFaceSolvesAsIfFactorisedOnIt) {
  std::mt19937 rng(13);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kTorque,
                                                            Discretisation::kHeun, 12));
  const int n = ocp.num_variables(), N = ocp.horizon();
  const Vec u = testing_support::random_interior_point(rng, ocp);
  Solvers solvers(ocp);
  Vec g(n);
  solvers.dense.evaluate_model(solvers.evaluator, u, g, HessianKind::kGaussNewton);
  solvers.riccati.evaluate_model(solvers.evaluator, u, g, HessianKind::kGaussNewton);
  Held face = every_third_held(n);
  ASSERT_EQ(solvers.dense.regularise(face), 0.0);
  ASSERT_EQ(solvers.riccati.regularise(face), 0.0);
  struct Change {
    int input;
    int held;
    int bordered;  // after the change
  };
  // Inputs 10 and 11 are u_M at stages 11 and 12, 2N - 1 is u_P at stage 12.
  for (const Change change : {Change{N - 1, 1, 1}, Change{2 * N - 1, 1, 2}, Change{N - 2, 1, 3},
                              Change{N - 1, 0, 2}, Change{0, 0, 0}}) {
    face.held[change.input] = change.held;
    face.list_free();
    ASSERT_TRUE(solvers.dense.factorise(face, 0.0));
    ASSERT_TRUE(solvers.riccati.factorise(face, 0.0));
    EXPECT_EQ(solvers.riccati.bordered(), change.bordered) << "input " << change.input;
    Vec p_dense = Vec::Random(n), p_riccati = p_dense;
    solvers.dense.solve(face, p_dense);
    solvers.riccati.solve(face, p_riccati);
    EXPECT_LT((p_dense - p_riccati).head(face.free_count).norm(),
              1e-8 * p_dense.head(face.free_count).norm())
        << "input " << change.input;
  }
}

// The exact Hessian away from the optimum is indefinite on some faces.
TEST(FaceSolver, RegularisationMakesAnIndefiniteFacePositiveDefinite) {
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
    const Held face = every_third_held(n);
    const Eigen::MatrixXd H_FF = reduced(H, face);
    if (least_eigenvalue(H_FF) >= 0.0) continue;
    ++indefinite;
    Solvers solvers(ocp);
    for (const bool structured : {false, true}) {
      Vec g_step(n);
      solvers[structured].evaluate_model(solvers.evaluator, u, g_step, HessianKind::kExact);
      const std::optional<double> tau = solvers[structured].regularise(face);
      ASSERT_TRUE(tau.has_value());
      ASSERT_GT(*tau, 0.0);
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(face.free_count, face.free_count);
      EXPECT_GT(least_eigenvalue(H_FF + *tau * I), 0.0) << "structured " << structured;
      // The sequence grows by 4 at most: a quarter of tau was not enough
      // (up to rounding at the boundary).
      EXPECT_LT(least_eigenvalue(H_FF + 0.25 * *tau * I), 1e-9 * H_FF.norm());
    }
  }
  EXPECT_EQ(indefinite, 3) << "too few indefinite faces to test";
}

// The dense solver's bound on 1 / lambda_min of the face's Hessian scaled
// to a unit diagonal (what the single-precision certificate rests on): at
// least the true value, at most the face's size times it (a trace bound),
// on faces of the model's Gauss-Newton Hessian. The Riccati solver gives
// none.
TEST(FaceSolver, TheScaledInverseBoundLiesBetweenTheTrueValueAndNTimesIt) {
  std::mt19937 rng(17);
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    const Ocp ocp(
        testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 5));
    const int n = ocp.num_variables();
    const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
    Solvers solvers(ocp);
    Vec g(n);
    solvers.dense.evaluate_model(solvers.evaluator, u, g, HessianKind::kGaussNewton);
    Eigen::MatrixXd H(n, n);
    Vec e(n), column(n);
    for (int j = 0; j < n; ++j) {
      e.setUnit(j);
      solvers.dense.multiply(e, column);
      H.col(j) = column;
    }
    const Held face = every_third_held(n);
    ASSERT_TRUE(solvers.dense.factorise(face, 0.0));
    const Eigen::MatrixXd H_FF = reduced(H, face);
    const Eigen::VectorXd s = H_FF.diagonal().cwiseSqrt().cwiseInverse();
    const double exact = 1.0 / least_eigenvalue(s.asDiagonal() * H_FF * s.asDiagonal());
    const double bound = solvers.dense.scaled_inverse_bound(face);
    EXPECT_GE(bound, exact * (1 - 1e-9)) << "objective " << int(objective);
    EXPECT_LE(bound, face.free_count * exact * (1 + 1e-9)) << "objective " << int(objective);
    solvers.riccati.evaluate_model(solvers.evaluator, u, g, HessianKind::kGaussNewton);
    ASSERT_TRUE(solvers.riccati.factorise(face, 0.0));
    EXPECT_EQ(solvers.riccati.scaled_inverse_bound(face), std::numeric_limits<double>::infinity());
  }
}

// An overflowing Hessian exhausts the safeguard: no tau, no factorisation.
TEST(FaceSolver, AnOverflowingHessianHasNoRegularisation) {
  std::mt19937 rng(29);
  OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                Discretisation::kHeun, 5);
  d.cost.weights.w1 = -1e305;  // the exact Hessian's curvature overflows to -inf
  const Ocp ocp(d);
  const Vec u = testing_support::random_interior_point(rng, ocp);
  Solvers solvers(ocp);
  const Held face = every_third_held(ocp.num_variables());
  for (const bool structured : {false, true}) {
    Vec g(ocp.num_variables());
    solvers[structured].evaluate_model(solvers.evaluator, u, g, HessianKind::kExact);
    EXPECT_FALSE(solvers[structured].regularise(face).has_value()) << "structured " << structured;
  }
}

// A chord step's evaluation (J and g alone) overwrites the evaluator's
// workspace, not the model.
TEST(FaceSolver, AnEvaluationWithoutTheHessianKeepsTheModel) {
  std::mt19937 rng(3);
  const Ocp ocp(testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                            Discretisation::kHeun, 12));
  const int n = ocp.num_variables();
  Solvers solvers(ocp);
  for (const bool structured : {false, true}) {
    const Vec u1 = testing_support::random_interior_point(rng, ocp);
    const Vec u2 = testing_support::random_interior_point(rng, ocp);
    Vec g(n), v = Vec::Random(n), before(n), after(n);
    solvers[structured].evaluate_model(solvers.evaluator, u1, g, HessianKind::kGaussNewton);
    solvers[structured].multiply(v, before);
    EXPECT_EQ(solvers.evaluator.cost_gradient(u2, g), ocp.cost(u2));
    solvers[structured].multiply(v, after);
    EXPECT_EQ(before, after) << "structured " << structured;
  }
}

TEST(FaceSolver, ANonFiniteModelIsReported) {
  std::mt19937 rng(5);
  OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                Discretisation::kHeun, 12);
  const Ocp ocp(d);
  const int n = ocp.num_variables();
  Vec u = testing_support::random_interior_point(rng, ocp);
  u[3] = std::numeric_limits<double>::quiet_NaN();
  Solvers solvers(ocp);
  for (const bool structured : {false, true}) {
    Vec g(n);
    solvers[structured].evaluate_model(solvers.evaluator, u, g, HessianKind::kGaussNewton);
    EXPECT_FALSE(solvers[structured].is_finite()) << "structured " << structured;
  }
}

}  // namespace
}  // namespace hst::projected_newton
