// Ipopt (interior point, through its C++ TNLP interface) on the OCP with the
// exact gradient and Hessian, or Ipopt's limited-memory quasi-Newton Hessian.
// Options are validated when the solver is built, against Ipopt's own option
// registry; any Ipopt option can be passed through by name.
#pragma once

#include <memory>
#include <string>

#include "core/enum_names.hpp"
#include "solvers/pass_through.hpp"
#include "solvers/solver.hpp"

namespace Ipopt {
class IpoptApplication;
}

namespace hst {

class IpoptSolver;

enum class IpoptHessian { kExact, kLimitedMemory };
inline constexpr EnumNames<IpoptHessian, 2> kIpoptHessianNames{
    {{IpoptHessian::kExact, "exact"}, {IpoptHessian::kLimitedMemory, "limited-memory"}}};

struct IpoptOptions {
  using Solver = IpoptSolver;

  double tolerance = 1e-8;                      // tol
  double acceptable_tolerance = 1e-6;           // acceptable_tol
  int max_iterations = 3000;                    // max_iter
  double max_cpu_time_s = 1e6;                  // max_cpu_time
  std::string mu_strategy = "monotone";         // monotone | adaptive
  IpoptHessian hessian = IpoptHessian::kExact;  // hessian_approximation
  // When it starts from the caller's guess, also start from the previous
  // solve's bound multipliers (Ipopt's warm_start_init_point).
  bool reuse_multipliers = false;
  std::string linear_solver = "mumps";
  int print_level = 0;
  InitialGuess initial_guess = InitialGuess::kWarmStart;
  // Any other Ipopt option by name, type checked against Ipopt's registry.
  PassThroughOptions ipopt{};

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("tolerance", tolerance);
    v.field("acceptable_tolerance", acceptable_tolerance);
    v.field("max_iterations", max_iterations);
    v.field("max_cpu_time_s", max_cpu_time_s);
    v.field("mu_strategy", mu_strategy);
    v.field("hessian", hessian, kIpoptHessianNames);
    v.field("reuse_multipliers", reuse_multipliers);
    v.field("linear_solver", linear_solver);
    v.field("print_level", print_level);
    v.field("initial_guess", initial_guess, kInitialGuessNames);
    v.field("ipopt", ipopt);
  }
  // Ranges only; the constructor checks every value against Ipopt's registry.
  void validate() const;
};

class IpoptSolver final : public Solver {
 public:
  // Throws ConfigError naming the option when Ipopt rejects it.
  explicit IpoptSolver(const IpoptOptions& options);
  ~IpoptSolver() override;
  const IpoptOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  IpoptOptions options_;
  struct Application;
  std::unique_ptr<Application> app_;
};

}  // namespace hst
