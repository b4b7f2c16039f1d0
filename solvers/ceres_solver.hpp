// Ceres Solver on the OCP as the nonlinear least-squares problem it is:
// J = |rho(U)|^2 with the 4N stage residuals of core/ocp.hpp, differentiated
// by Ceres' own automatic differentiation (ceres::Jet through the templated
// model), the box bounds as Ceres parameter bounds. Ceres accepts bounds in
// its trust-region minimiser only (its line-search minimiser refuses them),
// so the choice is the trust-region strategy: Levenberg-Marquardt or dogleg
// (traditional or subspace), with a dense linear solver.
#pragma once

#include "solvers/solver.hpp"

namespace hst {

class CeresSolver;

enum class CeresStrategy { kLevenbergMarquardt, kDogleg };
enum class CeresDogleg { kTraditional, kSubspace };
enum class CeresLinearSolver { kDenseQr, kDenseNormalCholesky };

inline constexpr EnumNames<CeresStrategy, 2> kCeresStrategyNames{
    {{CeresStrategy::kLevenbergMarquardt, "levenberg_marquardt"},
     {CeresStrategy::kDogleg, "dogleg"}}};
inline constexpr EnumNames<CeresDogleg, 2> kCeresDoglegNames{
    {{CeresDogleg::kTraditional, "traditional"}, {CeresDogleg::kSubspace, "subspace"}}};
inline constexpr EnumNames<CeresLinearSolver, 2> kCeresLinearSolverNames{
    {{CeresLinearSolver::kDenseQr, "dense_qr"},
     {CeresLinearSolver::kDenseNormalCholesky, "dense_normal_cholesky"}}};

struct CeresOptions {
  using Solver = CeresSolver;

  CeresStrategy trust_region_strategy = CeresStrategy::kLevenbergMarquardt;
  CeresDogleg dogleg_type = CeresDogleg::kTraditional;
  CeresLinearSolver linear_solver = CeresLinearSolver::kDenseQr;
  int max_num_iterations = 200;
  // Ceres' three tests: relative cost change, max-norm of the projected
  // gradient (absolute, hence scale_objective), relative step.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double initial_trust_region_radius = 1e4;
  bool use_nonmonotonic_steps = false;
  double max_solver_time_s = 0.0;  // 0: none
  bool scale_objective = true;     // residuals / sqrt(J(u_0)): Ceres sees J / J(u_0)
  InitialGuess initial_guess = InitialGuess::kWarmStart;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("trust_region_strategy", trust_region_strategy, kCeresStrategyNames);
    v.field("dogleg_type", dogleg_type, kCeresDoglegNames);
    v.field("linear_solver", linear_solver, kCeresLinearSolverNames);
    v.field("max_num_iterations", max_num_iterations);
    v.field("function_tolerance", function_tolerance);
    v.field("gradient_tolerance", gradient_tolerance);
    v.field("parameter_tolerance", parameter_tolerance);
    v.field("initial_trust_region_radius", initial_trust_region_radius);
    v.field("use_nonmonotonic_steps", use_nonmonotonic_steps);
    v.field("max_solver_time_s", max_solver_time_s);
    v.field("scale_objective", scale_objective);
    v.field("initial_guess", initial_guess, kInitialGuessNames);
  }
  // Throws ConfigError naming the field; Ceres' own check of its options too.
  void validate() const;
};

class CeresSolver final : public Solver {
 public:
  explicit CeresSolver(const CeresOptions& options);
  const CeresOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  CeresOptions options_;
};

}  // namespace hst
