// The Hessian's stage form and its Riccati recursion
// (solvers/projected_newton/stage_form.hpp) against the dense Hessian of the same point: the
// product H v, and the face step (H_FF + tau I) p = r with inputs held, with and without the
// input-rate term (4- and 6-state stages), for both Hessians, and for the
// Gauss-Newton one by its factors. A wrong stage model only slows
// projected_newton down (the gradient is exact), so the converged points
// cannot show it; these products can.
#include "solvers/projected_newton/stage_form.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "../../core/random_instances.hpp"

namespace hst::projected_newton {
namespace {

// factored: the Gauss-Newton form by its factors (load_gauss_newton).
template <int NS>
void expect_stage_form_matches_dense(const Ocp& ocp, HessianKind kind, std::mt19937& rng,
                                     bool factored = false) {
  const int n = ocp.num_variables();
  const Eigen::VectorXd u = testing_support::random_interior_point(rng, ocp);
  OcpWorkspace workspace(ocp.horizon());
  Eigen::VectorXd g(n), g_dense(n);
  Eigen::MatrixXd H(n, n);
  StageForm<double, NS> stages(ocp.horizon());
  if constexpr (NS == 4) {
    if (factored) {
      ocp.cost_gradient_stage_factors(u, g, workspace);
      stages.load_gauss_newton(workspace);
    }
  }
  if (!factored) {
    ocp.cost_gradient_stage_hessians(u, g, kind, workspace);
    stages.load(ocp, workspace);
  }
  if (kind == HessianKind::kExact) {
    ocp.cost_gradient_hessian(u, g_dense, H, workspace);
  } else {
    ocp.cost_gradient_gauss_newton(u, g_dense, H, workspace);
  }
  EXPECT_LT((g - g_dense).norm(), 1e-12 * g.norm());

  const Eigen::VectorXd v = Eigen::VectorXd::Random(n);
  Eigen::VectorXd Hv(n);
  stages.multiply(v, Hv);
  EXPECT_LT((Hv - H * v).norm(), 1e-10 * (H * v).norm());

  // A face: every third input held. tau makes H_FF + tau I positive definite.
  Eigen::VectorXi held = Eigen::VectorXi::Zero(n);
  for (int i = 0; i < n; i += 3) held[i] = 1;
  const double tau =
      std::max(0.0, -Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff()) +
      1e-6 * H.norm();
  double largest_pivot = 0.0;
  ASSERT_EQ(stages.factorise(ocp.horizon() - 1, held, tau, largest_pivot), -1);
  Eigen::VectorXd rhs = Eigen::VectorXd::Random(n);
  for (int i = 0; i < n; ++i) rhs[i] *= 1 - held[i];
  Eigen::VectorXd p = rhs;
  stages.solve(p);
  Eigen::VectorXd residual = (H + tau * Eigen::MatrixXd::Identity(n, n)) * p - rhs;
  for (int i = 0; i < n; ++i) {
    if (held[i]) {
      EXPECT_EQ(p[i], 0.0) << "held input " << i;
      residual[i] = 0.0;  // a held input's row is not an equation
    }
  }
  EXPECT_LT(residual.norm(), 1e-8 * rhs.norm());
}

TEST(StageForm, ProductAndFaceStepMatchTheDenseHessian) {
  std::mt19937 rng(31);
  int checked = 0;
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    for (const bool input_rate : {false, true}) {
      OcpDefinition d =
          testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 12);
      if (input_rate) {
        d.cost.weights.w_du_M = 0.5 * d.cost.weights.w1;
        d.cost.weights.w_du_P = 3.0 * d.cost.weights.w1;
        d.previous_input << 0.7, -0.2;
      }
      const Ocp ocp(d);
      for (const HessianKind kind : {HessianKind::kExact, HessianKind::kGaussNewton}) {
        if (input_rate) {
          expect_stage_form_matches_dense<6>(ocp, kind, rng);
        } else {
          expect_stage_form_matches_dense<4>(ocp, kind, rng);
          if (kind == HessianKind::kGaussNewton) {
            expect_stage_form_matches_dense<4>(ocp, kind, rng, true);
            ++checked;
          }
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 10);
}

}  // namespace
}  // namespace hst::projected_newton
