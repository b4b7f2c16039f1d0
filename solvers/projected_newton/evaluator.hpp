// The Ocp's values and derivatives for the minimiser, each evaluation counted.
//
// The minimiser's evaluations of the Ocp: J, its gradient and the forms of
// its Hessian that the face solvers read (dense, or by stages), on one
// workspace sized for the horizon, each one counted in the solve's result.
#pragma once

#include "core/ocp.hpp"
#include "solvers/projected_newton/face_solver.hpp"
#include "solvers/solve_result.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
class Evaluator {
 public:
  explicit Evaluator(int horizon) : workspace_(horizon) {}

  // The problem of a solve, and the result that counts its evaluations.
  void start(const BasicOcp<T>& ocp, SolveResult& result) {
    ocp_ = &ocp;
    result_ = &result;
  }

  const BasicOcp<T>& ocp() const { return *ocp_; }
  // The stage form of the last evaluation by stages.
  const BasicOcpWorkspace<T>& workspace() const { return workspace_; }

  T cost(const Vector<T, kMax>& u) {
    ++result_->cost_evaluations;
    return ocp_->cost(u);
  }

  T cost_gradient(const Vector<T, kMax>& u, Vector<T, kMax>& g) {
    count(false);
    return ocp_->cost_gradient(u, g, workspace_);
  }

  T dense_hessian(const Vector<T, kMax>& u, Vector<T, kMax>& g, HessianKind kind,
                  Matrix<T, kMax>& H) {
    count(true);
    return kind == HessianKind::kExact ? ocp_->cost_gradient_hessian(u, g, H, workspace_)
                                       : ocp_->cost_gradient_gauss_newton(u, g, H, workspace_);
  }

  // Each stage's Hessian (of `kind`) into the workspace.
  T stage_hessians(const Vector<T, kMax>& u, Vector<T, kMax>& g, HessianKind kind) {
    count(true);
    return ocp_->cost_gradient_stage_hessians(u, g, kind, workspace_);
  }

  // The Gauss-Newton Hessian's stage factors into the workspace.
  T stage_factors(const Vector<T, kMax>& u, Vector<T, kMax>& g) {
    count(true);
    return ocp_->cost_gradient_stage_factors(u, g, workspace_);
  }

  // Evaluations of J made elsewhere (the framework's check).
  void add_cost_evaluations(int count) { result_->cost_evaluations += count; }

 private:
  void count(bool with_hessian) {
    ++result_->cost_evaluations;
    ++result_->gradient_evaluations;
    if (with_hessian) ++result_->hessian_evaluations;
  }

  BasicOcpWorkspace<T> workspace_;
  const BasicOcp<T>* ocp_ = nullptr;
  SolveResult* result_ = nullptr;
};

}  // namespace hst::projected_newton
