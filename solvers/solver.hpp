// The one interface every optimiser is used through. solve() is non-virtual:
// it checks the initial guess once, times the back end's do_solve(), and then
// measures cost, bound violation and projected-gradient norm itself, so that
// no back end is trusted for the figures that are compared.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "core/ocp.hpp"
#include "solvers/solve_result.hpp"

namespace hst {

// Per-solve limits every back end honours as far as its library allows.
struct SolveBudget {
  double max_wall_time_s = std::numeric_limits<double>::infinity();
  int max_iterations = std::numeric_limits<int>::max();
};

class Solver {
 public:
  explicit Solver(std::string name) : name_(std::move(name)) {}
  virtual ~Solver() = default;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  const std::string& name() const { return name_; }

  // `warm_start`, when given, is an initial guess of size 2N (already shifted
  // by the caller); whether it is used is the solver's option.
  SolveResult solve(const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm_start = std::nullopt,
                    const SolveBudget& budget = {});

 protected:
  // Fills u, status, native outcome, counts and initial_guess.
  virtual void do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start,
                        const SolveBudget& budget, SolveResult& result) = 0;

 private:
  std::string name_;
};

}  // namespace hst
