#include "solvers/nlopt_solver.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <vector>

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

NloptSolver::NloptSolver(NloptOptions options, const std::string& path)
    : Solver("nlopt"), options_(std::move(options)) {
  algorithm_ = nlopt_algorithm_from_string(options_.algorithm.c_str());
  if (algorithm_ < 0) {
    std::vector<std::string> names;
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
      names.emplace_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a)));
    }
    std::string message = "unknown NLopt algorithm '" + options_.algorithm + "'";
    const std::string suggestion = closest_match(options_.algorithm, names);
    if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
    throw ConfigError(path + ".algorithm", message);
  }
  if (needs_more_than_bounds(options_.algorithm)) {
    throw ConfigError(path + ".algorithm", "'" + options_.algorithm +
                                               "' needs a subsidiary optimiser; choose an "
                                               "algorithm that takes bound constraints directly");
  }
}

void NloptSolver::do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start,
                           const SolveBudget& budget, SolveResult& result) {
  const int n = ocp.num_variables();
  const Eigen::VectorXd initial = ocp.project(warm_start ? *warm_start : Eigen::VectorXd::Zero(n));
  result.initial_guess = warm_start ? "warm_start" : "zeros";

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
  opt.set_maxeval(std::min(options_.maxeval, budget.max_iterations));
  double maxtime = options_.maxtime_s;
  if (std::isfinite(budget.max_wall_time_s)) {
    maxtime = maxtime > 0.0 ? std::min(maxtime, budget.max_wall_time_s) : budget.max_wall_time_s;
  }
  opt.set_maxtime(maxtime);

  // NLopt leaves its best point in x whether it succeeds or throws.
  std::vector<double> x(initial.data(), initial.data() + n);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception& e) {
    result.message = e.what();
  }
  const nlopt::result outcome = opt.last_optimize_result();
  result.native_status = static_cast<int>(outcome);
  result.status = map_status(outcome);
  result.message = result.message.empty()
                       ? result_name(outcome)
                       : std::string(result_name(outcome)) + ": " + result.message;
  result.u = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
}

std::unique_ptr<Solver> make_nlopt(YamlMap& options) {
  NloptOptions o;
  o.algorithm = options.get_string("algorithm", o.algorithm);
  const auto non_negative = [&](const char* key, double fallback) {
    const double value = options.get_double(key, fallback);
    if (value < 0.0) options.fail(key, "must not be negative");
    return value;
  };
  o.xtol_rel = non_negative("xtol_rel", o.xtol_rel);
  o.xtol_abs = non_negative("xtol_abs", o.xtol_abs);
  o.ftol_rel = non_negative("ftol_rel", o.ftol_rel);
  o.ftol_abs = non_negative("ftol_abs", o.ftol_abs);
  o.maxtime_s = non_negative("maxtime_s", o.maxtime_s);
  o.maxeval = options.get_int("maxeval", o.maxeval);
  o.scale_objective = options.get_bool("scale_objective", o.scale_objective);
  if (o.maxeval < 1) options.fail("maxeval", "must be at least 1");
  return std::make_unique<NloptSolver>(o, options.path());
}

}  // namespace hst
