#include "solvers/ceres_solver.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/config_error.hpp"

namespace hst {
namespace {

// rho(U) scaled so that Ceres' cost 0.5 |f|^2 is J / scale.
struct ScaledResiduals {
  const Ocp& ocp;
  double factor;  // sqrt(2 / scale)

  template <typename T>
  bool operator()(T const* const* parameters, T* f) const {
    ocp.residuals(parameters[0], f);
    for (int i = 0; i < ocp.num_residuals(); ++i) f[i] *= factor;
    return true;
  }
};

ceres::Solver::Options native_options(const CeresOptions& o) {
  ceres::Solver::Options native;
  native.minimizer_type = ceres::TRUST_REGION;
  native.trust_region_strategy_type = o.trust_region_strategy == CeresStrategy::kDogleg
                                          ? ceres::DOGLEG
                                          : ceres::LEVENBERG_MARQUARDT;
  native.dogleg_type =
      o.dogleg_type == CeresDogleg::kSubspace ? ceres::SUBSPACE_DOGLEG : ceres::TRADITIONAL_DOGLEG;
  native.linear_solver_type = o.linear_solver == CeresLinearSolver::kDenseNormalCholesky
                                  ? ceres::DENSE_NORMAL_CHOLESKY
                                  : ceres::DENSE_QR;
  native.max_num_iterations = o.max_num_iterations;
  native.function_tolerance = o.function_tolerance;
  native.gradient_tolerance = o.gradient_tolerance;
  native.parameter_tolerance = o.parameter_tolerance;
  native.initial_trust_region_radius = o.initial_trust_region_radius;
  native.use_nonmonotonic_steps = o.use_nonmonotonic_steps;
  if (o.max_solver_time_s > 0.0) native.max_solver_time_in_seconds = o.max_solver_time_s;
  native.num_threads = 1;
  native.logging_type = ceres::SILENT;
  native.minimizer_progress_to_stdout = false;
  return native;
}

// NO_CONVERGENCE is either limit; Ceres says which only in its message.
// Ceres' iterations, its start ([0]) not counted; none when its
// preprocessing failed.
int iterations_of(const ceres::Solver::Summary& s) {
  return std::max(0, static_cast<int>(s.iterations.size()) - 1);
}

// NO_CONVERGENCE is either limit: the iterations Ceres made tell which (its
// message is for people, not for parsing).
SolveStatus map_status(const ceres::Solver::Summary& s, int max_iterations) {
  switch (s.termination_type) {
    case ceres::CONVERGENCE:
      return SolveStatus::kConverged;
    case ceres::NO_CONVERGENCE:
      return iterations_of(s) >= max_iterations ? SolveStatus::kIterationLimit
                                                : SolveStatus::kTimeLimit;
    case ceres::FAILURE:
      return std::isfinite(s.final_cost) ? SolveStatus::kSolverError : SolveStatus::kNumericalError;
    default:  // USER_SUCCESS, USER_FAILURE: no callback is installed
      return SolveStatus::kSolverError;
  }
}

}  // namespace

void CeresOptions::validate() const {
  if (max_num_iterations < 1) throw ConfigError("max_num_iterations", "must be at least 1");
  for (const auto& [key, value] : {std::pair{"function_tolerance", function_tolerance},
                                   std::pair{"gradient_tolerance", gradient_tolerance},
                                   std::pair{"parameter_tolerance", parameter_tolerance},
                                   std::pair{"max_solver_time_s", max_solver_time_s}}) {
    if (!(value >= 0.0 && std::isfinite(value))) {
      throw ConfigError(key, "must be finite and not negative");
    }
  }
  if (!(initial_trust_region_radius > 0.0 && std::isfinite(initial_trust_region_radius))) {
    throw ConfigError("initial_trust_region_radius", "must be positive and finite");
  }
  std::string error;
  if (!native_options(*this).IsValid(&error)) throw ConfigError("ceres", error);
}

CeresSolver::CeresSolver(const CeresOptions& options)
    : Solver("ceres", options.initial_guess, options.max_num_iterations), options_(options) {
  options_.validate();
}

void CeresSolver::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  if (!ocp.is_sum_of_squares()) {
    // The problem, not the program, is at fault: a status (Solver::solve).
    throw std::runtime_error("Ceres needs J as a sum of squares: no weight may be negative");
  }
  const int n = ocp.num_variables();
  Eigen::VectorXd u = request.initial;
  // J spans 1e3 to 1e12 across instances and Ceres' gradient test is
  // absolute, so by default Ceres sees J / J(u_0).
  const double J0 = ocp.cost(u);
  const double scale = options_.scale_objective && std::isfinite(J0) && J0 > 0.0 ? J0 : 1.0;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<ScaledResiduals, 4>(
      new ScaledResiduals{ocp, std::sqrt(2.0 / scale)});
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(ocp.num_residuals());
  ceres::Problem problem;  // owns `cost`
  problem.AddResidualBlock(cost, nullptr, u.data());
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(u.data(), i, ocp.lower_bounds()[i]);
    problem.SetParameterUpperBound(u.data(), i, ocp.upper_bounds()[i]);
  }
  ceres::Solver::Options native = native_options(options_);
  native.max_num_iterations = request.max_iterations;
  if (request.has_deadline()) {
    const double left = std::max(request.remaining_s(), 1e-9);
    native.max_solver_time_in_seconds = std::min(native.max_solver_time_in_seconds, left);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(native, &problem, &summary);

  result.u = u;
  result.status = map_status(summary, native.max_num_iterations);
  result.native_status = static_cast<int>(summary.termination_type);
  result.message = std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                   summary.message;
  result.iterations = iterations_of(summary);
  result.cost_evaluations = summary.num_residual_evaluations;
  result.gradient_evaluations = summary.num_jacobian_evaluations;
  result.setup_time_s = summary.preprocessor_time_in_seconds;
}

}  // namespace hst
