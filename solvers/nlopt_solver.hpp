// NLopt (its C++ API) on the OCP, any bound-constrained algorithm chosen by
// its NLopt name (LD_SLSQP, LD_LBFGS, LD_MMA, LD_CCSAQ,
// LD_TNEWTON_PRECOND_RESTART, LN_BOBYQA, LN_COBYLA, LN_SBPLX, ...), with the
// OCP's exact gradient for the gradient-based (LD_, GD_) ones. NLopt has no
// iterations: its objective evaluations are the iterations, and the budget's
// max_iterations caps maxeval.
#pragma once

#include <string>

#include "solvers/solver.hpp"

namespace hst {

class NloptSolver;

struct NloptOptions {
  using Solver = NloptSolver;

  std::string algorithm = "LD_SLSQP";
  double xtol_rel = 1e-10;
  double xtol_abs = 0.0;
  double ftol_rel = 1e-12;
  double ftol_abs = 0.0;
  int maxeval = 2000;
  double maxtime_s = 0.0;       // 0: none
  bool scale_objective = true;  // minimise J / J(u_0) (ftol_abs applies to that)
  InitialGuess initial_guess = InitialGuess::kWarmStart;

  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("algorithm", algorithm);
    v.field("xtol_rel", xtol_rel);
    v.field("xtol_abs", xtol_abs);
    v.field("ftol_rel", ftol_rel);
    v.field("ftol_abs", ftol_abs);
    v.field("maxeval", maxeval);
    v.field("maxtime_s", maxtime_s);
    v.field("scale_objective", scale_objective);
    v.field("initial_guess", initial_guess, kInitialGuessNames);
  }
  // Throws ConfigError naming the field (an unknown algorithm included).
  void validate() const;
};

class NloptSolver final : public Solver {
 public:
  explicit NloptSolver(const NloptOptions& options);
  const NloptOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  NloptOptions options_;
  int algorithm_;  // nlopt_algorithm
};

}  // namespace hst
