#include "solvers/nlopt_solver.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <vector>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hst {
namespace {

SolveStatus map_status(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      return SolveStatus::kConverged;
    case nlopt::MAXEVAL_REACHED:
      return SolveStatus::kIterationLimit;
    case nlopt::MAXTIME_REACHED:
      return SolveStatus::kTimeLimit;
    case nlopt::ROUNDOFF_LIMITED:
      return SolveStatus::kNumericalError;
    case nlopt::INVALID_ARGS:
      return SolveStatus::kInvalidInput;
    default:  // FAILURE, OUT_OF_MEMORY, FORCED_STOP
      return SolveStatus::kSolverError;
  }
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    case nlopt::FAILURE:
      return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    default:
      return "unknown";
  }
}

struct ObjectiveData {
  const Ocp& ocp;
  OcpWorkspace workspace;
  SolveResult& result;
  double scale;  // J is handed to NLopt divided by this
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& o = *static_cast<ObjectiveData*>(data);
  const Eigen::Map<const Eigen::VectorXd> u(x, n);
  ++o.result.cost_evaluations;
  ++o.result.iterations;
  if (grad == nullptr) return o.ocp.cost(u) / o.scale;
  ++o.result.gradient_evaluations;
  Eigen::Map<Eigen::VectorXd> g(grad, n);
  const double J = o.ocp.cost_gradient(u, g, o.workspace);
  g /= o.scale;
  return J / o.scale;
}

// Algorithms that need a subsidiary optimiser or constraints the OCP lacks.
bool needs_more_than_bounds(const std::string& name) {
  return name.find("AUGLAG") != std::string::npos || name.rfind("G_MLSL", 0) == 0;
}

}  // namespace

void NloptOptions::validate() const {
  if (nlopt_algorithm_from_string(algorithm.c_str()) < 0) {
    std::vector<std::string> names;
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
      names.emplace_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a)));
    }
    std::string message = "unknown NLopt algorithm '" + shortened(algorithm) + "'";
    const std::string suggestion = closest_match(algorithm, names);
    if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
    throw ConfigError("algorithm", message);
  }
  if (needs_more_than_bounds(algorithm)) {
    throw ConfigError("algorithm", "'" + algorithm +
                                       "' needs a subsidiary optimiser; choose an algorithm that "
                                       "takes bound constraints directly");
  }
  for (const auto& [key, value] : {std::pair{"xtol_rel", xtol_rel}, std::pair{"xtol_abs", xtol_abs},
                                   std::pair{"ftol_rel", ftol_rel}, std::pair{"ftol_abs", ftol_abs},
                                   std::pair{"maxtime_s", maxtime_s}}) {
    if (!(value >= 0.0)) throw ConfigError(key, "must not be negative");
  }
  if (maxeval < 1) throw ConfigError("maxeval", "must be at least 1");
}

NloptSolver::NloptSolver(const NloptOptions& options)
    : Solver("nlopt", options.initial_guess, options.maxeval), options_(options) {
  options_.validate();
  algorithm_ = nlopt_algorithm_from_string(options_.algorithm.c_str());
}

void NloptSolver::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  const int n = ocp.num_variables();
  const Eigen::VectorXd& initial = request.initial;
  nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm_), static_cast<unsigned>(n));
  const auto& lower = ocp.lower_bounds();
  const auto& upper = ocp.upper_bounds();
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  // J spans 1e3 to 1e12 across instances; NLopt's algorithms are not scale
  // invariant, so by default J enters as J / J(u_0).
  const double J0 = ocp.cost(initial);
  const double scale = options_.scale_objective && std::isfinite(J0) && J0 > 0.0 ? J0 : 1.0;
  ObjectiveData data{ocp, OcpWorkspace(ocp.horizon()), result, scale};
  opt.set_min_objective(objective, &data);
  opt.set_xtol_rel(options_.xtol_rel);
  opt.set_xtol_abs(options_.xtol_abs);
  opt.set_ftol_rel(options_.ftol_rel);
  opt.set_ftol_abs(options_.ftol_abs);
  opt.set_maxeval(request.max_iterations);
  double maxtime = options_.maxtime_s;
  if (request.has_deadline()) {
    // NLopt's clock starts here; what is left of the budget, and never 0 (none).
    const double left = std::max(request.remaining_s(), 1e-9);
    maxtime = maxtime > 0.0 ? std::min(maxtime, left) : left;
  }
  opt.set_maxtime(maxtime);

  // NLopt leaves its best point in x whether it succeeds or throws.
  std::vector<double> x(initial.data(), initial.data() + n);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::runtime_error& e) {  // NLopt's failures (roundoff, forced stop, ...)
    result.message = e.what();
  }  // std::invalid_argument (bad arguments: a bug) and bad_alloc go on
  const nlopt::result outcome = opt.last_optimize_result();
  result.native_status = static_cast<int>(outcome);
  result.status = map_status(outcome);
  result.message = result.message.empty()
                       ? result_name(outcome)
                       : std::string(result_name(outcome)) + ": " + result.message;
  result.u = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
}

}  // namespace hst
