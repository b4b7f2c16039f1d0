// Beyond the paper: a projected Newton method for the box-constrained OCP
// (Bertsekas, "Projected Newton methods for optimization problems with simple
// constraints", SIAM J. Control Optim. 20(2), 1982). At N = 5 the full 2N x 2N
// Hessian that the paper avoided is a 10 x 10 matrix, cheap to factorise;
// on long horizons the step on each face is a Riccati recursion over the
// Hessian's stage form instead (as HPIPM does for SQP), O(N) per face.
//
// Each iteration: the epsilon-active set (variables within eps of a bound with
// the gradient pushing outward) as the first guess of the face, the Newton
// step on the quadratic model over the box (the Gauss-Newton Hessian, J
// being a sum of squares, core/ocp.hpp, then the exact one where
// Gauss-Newton converges slowly; or either alone), found by
// a primal active-set loop from that face (variables the step would carry
// past a bound are held there; held ones whose multiplier has the wrong sign
// are released), a multiple of the identity added when the reduced Hessian
// is not positive definite (counted in safeguarded_steps), and an Armijo
// backtracking search along the projection arc P(u + alpha d). Converged
// when the projected-gradient norm is at most `tolerance`, when the Newton
// model predicts a decrease below 1e-12 |J|, or, where rounding stops the
// iteration, when the framework's check (convergence_check.hpp) finds no
// lower point.
//
// The search phase, for starts far from the optimum's active set (a cold
// start on a long horizon): when the active-set loop needs more than a few
// face changes, each one a refactorisation, the step is instead the Newton
// step on the epsilon-active face, projected onto the box by the search,
// which finds many active bounds at once (Bertsekas' projected Newton step).
// The phase ends after a step that changes few bounds (docs/solvers.md).
// Files: face_step.hpp (the model and its face steps), active_set.hpp (the
// step over the box), arc_search.hpp (the globalisation).
#pragma once

#include <memory>

#include "solvers/solver.hpp"

namespace hst {

class ProjectedNewton;

// How the Newton step on a face is solved: a Cholesky factorisation of the
// dense 2N x 2N reduced Hessian (O(N^3)), or a Riccati recursion over the
// stages of the Hessian's stage form (O(N), core/ocp.hpp). `auto`: dense up
// to N = 10, Riccati beyond.
enum class NewtonStep { kAuto, kDense, kRiccati };

inline constexpr EnumNames<NewtonStep, 3> kNewtonStepNames{{{NewtonStep::kAuto, "auto"},
                                                            {NewtonStep::kDense, "dense"},
                                                            {NewtonStep::kRiccati, "riccati"}}};

// When the search phase runs (docs/solvers.md): `auto` with the Riccati step
// (where a face change costs an O(N) refactorisation) and the Gauss-Newton
// Hessian, where it was measured to pay.
enum class SearchPhase { kAuto, kAlways, kNever };

inline constexpr EnumNames<SearchPhase, 3> kSearchPhaseNames{{{SearchPhase::kAuto, "auto"},
                                                              {SearchPhase::kAlways, "always"},
                                                              {SearchPhase::kNever, "never"}}};

// The Hessian of the Newton model: Gauss-Newton (J is a sum of squares,
// core/ocp.hpp; positive semidefinite, good far from the optimum), the exact
// one, or `hybrid`: Gauss-Newton until, near the optimum, its steps show
// linear convergence (each more than half the one before: the residuals are
// large there, as on torque steps at long horizons), the exact Hessian from
// then on, which converges quadratically (docs/solvers.md, "The worst
// case"). Hybrid starts with the exact one where J is no sum of squares.
enum class NewtonHessian { kHybrid, kGaussNewton, kExact };

inline constexpr EnumNames<NewtonHessian, 3> kNewtonHessianNames{
    {{NewtonHessian::kHybrid, "hybrid"},
     {NewtonHessian::kGaussNewton, "gauss_newton"},
     {NewtonHessian::kExact, "exact"}}};

struct ProjectedNewtonOptions {
  using Solver = ProjectedNewton;

  double tolerance = 1e-8;  // on the projected-gradient norm
  int max_iterations = 500;
  double armijo = 1e-4;              // sufficient-decrease fraction
  double backtracking = 0.5;         // step shrink factor in (0, 1)
  double active_set_epsilon = 1e-4;  // Bertsekas' epsilon (upper limit)
  NewtonHessian hessian = NewtonHessian::kHybrid;
  NewtonStep step = NewtonStep::kAuto;
  SearchPhase search_phase = SearchPhase::kAuto;
  InitialGuess initial_guess = InitialGuess::kWarmStart;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("tolerance", tolerance);
    v.field("max_iterations", max_iterations);
    v.field("armijo", armijo);
    v.field("backtracking", backtracking);
    v.field("active_set_epsilon", active_set_epsilon);
    v.field("hessian", hessian, kNewtonHessianNames);
    v.field("step", step, kNewtonStepNames);
    v.field("search_phase", search_phase, kSearchPhaseNames);
    v.field("initial_guess", initial_guess, kInitialGuessNames);
  }
  // Throws ConfigError naming the field.
  void validate() const;
};

class ProjectedNewton final : public Solver {
 public:
  explicit ProjectedNewton(const ProjectedNewtonOptions& options);
  ~ProjectedNewton() override;
  const ProjectedNewtonOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  ProjectedNewtonOptions options_;
  struct Storage;  // iteration storage, reused while the horizon stays the same
  std::unique_ptr<Storage> storage_;
};

}  // namespace hst
