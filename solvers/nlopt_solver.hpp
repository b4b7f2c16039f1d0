// NLopt (its C++ API) on the OCP, any bound-constrained algorithm chosen by
// its NLopt name (LD_SLSQP, LD_LBFGS, LD_MMA, LD_CCSAQ,
// LD_TNEWTON_PRECOND_RESTART, LN_BOBYQA, LN_COBYLA, LN_SBPLX, ...), with the
// OCP's exact gradient for the gradient-based (LD_, GD_) ones. NLopt has no
// iterations: its objective evaluations are the iterations, and the budget's
// max_iterations caps maxeval.
#pragma once

#include <memory>
#include <string>

#include "solvers/solver.hpp"
#include "config/yaml_map.hpp"

namespace hst {

struct NloptOptions {
  std::string algorithm = "LD_SLSQP";
  double xtol_rel = 1e-10;
  double xtol_abs = 0.0;
  double ftol_rel = 1e-12;
  double ftol_abs = 0.0;
  int maxeval = 2000;
  double maxtime_s = 0.0;       // 0: none
  bool scale_objective = true;  // minimise J / J(u_0) (ftol_abs applies to that)
};

class NloptSolver final : public Solver {
 public:
  // Throws ConfigError (under `path`) for an unknown or unsupported algorithm.
  explicit NloptSolver(NloptOptions options, const std::string& path = "solver.options");
  const NloptOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start, const SolveBudget& budget,
                SolveResult& result) override;

 private:
  NloptOptions options_;
  int algorithm_;  // nlopt_algorithm
};

std::unique_ptr<Solver> make_nlopt(YamlMap& options);

}  // namespace hst
