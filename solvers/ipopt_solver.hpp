// Ipopt (interior point, through its C++ TNLP interface) on the OCP with the
// exact gradient and Hessian, or Ipopt's limited-memory quasi-Newton Hessian.
// Options are validated when the solver is built, against Ipopt's own option
// registry; any Ipopt option can be passed through by name.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "solvers/solver.hpp"
#include "config/yaml_map.hpp"

namespace Ipopt {
class IpoptApplication;
}

namespace hst {

struct IpoptOptions {
  double tolerance = 1e-8;               // tol
  double acceptable_tolerance = 1e-6;    // acceptable_tol
  int max_iterations = 3000;             // max_iter
  double max_cpu_time_s = 1e6;           // max_cpu_time
  std::string mu_strategy = "monotone";  // monotone | adaptive
  std::string hessian = "exact";         // exact | limited-memory
  // Start from the caller's guess with the previous solve's bound
  // multipliers (warm_start_init_point); otherwise from the guess alone.
  bool warm_start = false;
  std::string linear_solver = "mumps";
  int print_level = 0;
  // Any other Ipopt option by name, type checked against Ipopt's registry.
  std::vector<std::pair<std::string, std::variant<double, int, std::string>>> passthrough;
};

class IpoptSolver final : public Solver {
 public:
  // Throws ConfigError (under `path`) when Ipopt rejects an option.
  IpoptSolver(IpoptOptions options, const std::string& path = "solver.options");
  ~IpoptSolver() override;
  const IpoptOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start, const SolveBudget& budget,
                SolveResult& result) override;

 private:
  IpoptOptions options_;
  struct Application;
  std::unique_ptr<Application> app_;
};

std::unique_ptr<Solver> make_ipopt(YamlMap& options);

}  // namespace hst
