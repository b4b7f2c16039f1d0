// projected_newton's options (minimiser.hpp has the algorithm they set).
#pragma once

#include "solvers/precision.hpp"
#include "solvers/solve_result.hpp"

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
  // single: the iteration in float on BasicOcp<float> (precision.hpp); the
  // answer is judged in double like every other.
  Precision precision = Precision::kDouble;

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
    v.field("precision", precision, kPrecisionNames);
  }
  // Throws ConfigError naming the field.
  void validate() const;
};

}  // namespace hst
