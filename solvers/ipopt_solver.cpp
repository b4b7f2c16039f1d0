#include "solvers/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hst {
namespace {

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

// MUMPS keeps global state: its solver is made, used and freed by one Ipopt
// at a time in the process, and Ipopt is set up under the same lock. The campaign keeps Ipopt's
// runs apart (registry.hpp); this guards the closed loop's reference solves
// (experiments/step_optimum.hpp) beside them, which make and free an Ipopt
// per run.
std::mutex& mumps_mutex() {
  static std::mutex mutex;
  return mutex;
}

SolveStatus map_status(Ipopt::ApplicationReturnStatus status, bool deadline_hit) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kConverged;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kTimeLimit;
    case Ipopt::User_Requested_Stop:
      return deadline_hit ? SolveStatus::kTimeLimit : SolveStatus::kSolverError;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
      return SolveStatus::kNumericalError;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
      return SolveStatus::kInvalidInput;
    default:  // infeasibility (impossible with bounds only), exceptions, memory, internal errors
      return SolveStatus::kSolverError;
  }
}

const char* status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown";
}

// The OCP as Ipopt sees it: 2N variables, box bounds, no constraints, a
// dense lower-triangular Hessian.
class OcpTnlp final : public Ipopt::TNLP {
 public:
  struct Multipliers {
    Eigen::VectorXd lower, upper;
  };

  OcpTnlp(const Ocp& ocp, const Eigen::VectorXd& start, const Multipliers* warm_multipliers,
          Clock::time_point deadline, SolveResult& result)
      : ocp_(ocp),
        start_(start),
        warm_(warm_multipliers),
        deadline_(deadline),
        result_(result),
        workspace_(ocp.horizon()),
        gradient_(ocp.num_variables()),
        hessian_(ocp.num_variables(), ocp.num_variables()) {}

  bool deadline_hit = false;
  bool started = false;
  Clock::time_point set_up_at;
  Multipliers final_multipliers;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = ocp_.num_variables();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    Eigen::Map<Eigen::VectorXd>(x_l, n) = ocp_.lower_bounds();
    Eigen::Map<Eigen::VectorXd>(x_u, n) = ocp_.upper_bounds();
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index, bool, Number*) override {
    if (!started) {
      started = true;
      set_up_at = Clock::now();
    }
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = start_;
    if (init_z) {
      if (warm_ == nullptr) return false;  // asked for multipliers we do not have
      Eigen::Map<Eigen::VectorXd>(z_L, n) = warm_->lower;
      Eigen::Map<Eigen::VectorXd>(z_U, n) = warm_->upper;
    }
    return true;  // m = 0: there are no constraint multipliers to set
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    ++result_.cost_evaluations;
    f = ocp_.cost(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    ++result_.gradient_evaluations;
    Eigen::Map<Eigen::VectorXd> g(grad, n);
    ocp_.cost_gradient(Eigen::Map<const Eigen::VectorXd>(x, n), g, workspace_);
    return g.allFinite();
  }

  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {  // structure: the dense lower triangle, row by row
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      }
      return true;
    }
    ++result_.hessian_evaluations;
    ocp_.cost_gradient_hessian(Eigen::Map<const Eigen::VectorXd>(x, n), gradient_, hessian_,
                               workspace_);
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) values[k] = obj_factor * hessian_(i, j);
    }
    return hessian_.allFinite();
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iteration, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    result_.iterations = iteration;
    if (Clock::now() > deadline_) {
      deadline_hit = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.u = Eigen::Map<const Eigen::VectorXd>(x, n);
    final_multipliers.lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    final_multipliers.upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
  }

 private:
  const Ocp& ocp_;
  const Eigen::VectorXd& start_;
  const Multipliers* warm_;
  Clock::time_point deadline_;
  SolveResult& result_;
  OcpWorkspace workspace_;
  Eigen::VectorXd gradient_;
  Eigen::MatrixXd hessian_;
};

}  // namespace

struct IpoptSolver::Application {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> ipopt;
  std::optional<OcpTnlp::Multipliers> previous;  // bound multipliers of the last solve
};

void IpoptOptions::validate() const {
  if (!(tolerance > 0.0)) throw ConfigError("tolerance", "must be positive");
  if (!(acceptable_tolerance > 0.0)) throw ConfigError("acceptable_tolerance", "must be positive");
  if (max_iterations < 1) throw ConfigError("max_iterations", "must be at least 1");
  if (!(max_cpu_time_s > 0.0)) throw ConfigError("max_cpu_time_s", "must be positive");
}

IpoptSolver::IpoptSolver(const IpoptOptions& options)
    : Solver("ipopt", options.initial_guess, options.max_iterations),
      options_(options),
      app_(std::make_unique<Application>()) {
  options_.validate();
  const std::lock_guard<std::mutex> one_at_a_time(mumps_mutex());  // Ipopt's set-up too
  // No console journal unless output is asked for: Ipopt prints nothing else.
  app_->ipopt = new Ipopt::IpoptApplication(options_.print_level > 0);
  // An exception in a callback keeps its type and message (Solver::solve
  // makes a runtime_error a status); Ipopt would reduce it to a code.
  app_->ipopt->RethrowNonIpoptException(true);
  Ipopt::OptionsList& list = *app_->ipopt->Options();
  // `key` is the option's name in hstbench.
  const auto set = [&](const std::string& name, const PassThroughValue& value,
                       const std::string& key) {
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option =
        app_->ipopt->RegOptions()->GetOption(name);
    if (!Ipopt::IsValid(option))
      throw ConfigError(key, "Ipopt has no option '" + shortened(name) + "'");
    bool accepted = false;
    switch (option->Type()) {
      case Ipopt::OT_Number:
        if (const double* v = std::get_if<double>(&value))
          accepted = list.SetNumericValue(name, *v);
        else if (const int* i = std::get_if<int>(&value))
          accepted = list.SetNumericValue(name, *i);
        break;
      case Ipopt::OT_Integer:
        if (const int* v = std::get_if<int>(&value)) accepted = list.SetIntegerValue(name, *v);
        break;
      case Ipopt::OT_String:
        if (const std::string* v = std::get_if<std::string>(&value)) {
          accepted = list.SetStringValue(name, *v);
        }
        break;
      default:
        break;
    }
    if (!accepted) {
      throw ConfigError(key, "Ipopt rejected the value for its option '" + name +
                                 "' (see Ipopt's documentation for type and range)");
    }
  };
  set("tol", options_.tolerance, "tolerance");
  set("acceptable_tol", options_.acceptable_tolerance, "acceptable_tolerance");
  set("max_iter", options_.max_iterations, "max_iterations");
  set("max_cpu_time", options_.max_cpu_time_s, "max_cpu_time_s");
  set("mu_strategy", options_.mu_strategy, "mu_strategy");
  set("hessian_approximation", std::string(enum_name(kIpoptHessianNames, options_.hessian)),
      "hessian");
  set("linear_solver", options_.linear_solver, "linear_solver");
  set("print_level", options_.print_level, "print_level");
  set("sb", std::string("yes"), "ipopt.sb");  // no banner
  for (const auto& [name, value] : options_.ipopt) set(name, value, "ipopt." + name);
  const Ipopt::ApplicationReturnStatus status = app_->ipopt->Initialize();
  if (status != Ipopt::Solve_Succeeded) {
    throw ConfigError("", std::string("Ipopt did not accept the options: ") + status_name(status));
  }
}

// Freeing the application frees its MUMPS instance.
IpoptSolver::~IpoptSolver() {
  const std::lock_guard<std::mutex> one_at_a_time(mumps_mutex());
  app_.reset();
}

void IpoptSolver::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  const int n = ocp.num_variables();
  const OcpTnlp::Multipliers* multipliers = nullptr;
  if (options_.reuse_multipliers && request.start != InitialGuess::kZeros && app_->previous &&
      app_->previous->lower.size() == n) {
    multipliers = &*app_->previous;
  }
  Ipopt::OptionsList& list = *app_->ipopt->Options();
  list.SetStringValue("warm_start_init_point", multipliers ? "yes" : "no");
  list.SetIntegerValue("max_iter", request.max_iterations);
  Ipopt::SmartPtr<OcpTnlp> nlp =
      new OcpTnlp(ocp, request.initial, multipliers, request.deadline, result);
  const std::lock_guard<std::mutex> one_at_a_time(mumps_mutex());
  const Ipopt::ApplicationReturnStatus status = app_->ipopt->OptimizeTNLP(nlp);
  result.status = map_status(status, nlp->deadline_hit);
  result.native_status = static_cast<int>(status);
  result.message = status_name(status);
  if (nlp->started) {
    result.setup_time_s = std::chrono::duration<double>(nlp->set_up_at - request.started).count();
  }
  if (result.u.size() == n) app_->previous = nlp->final_multipliers;
}

}  // namespace hst
