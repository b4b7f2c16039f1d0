// The one interface every optimiser is used through. solve() is non-virtual
// (Drake's SolverBase habit): it checks the initial guess and the budget,
// resolves the start, the iteration limit and the deadline once for every
// back end, times the back end's do_solve(), and then measures cost, bound
// violation and projected-gradient norm itself, so that no back end is
// trusted for the figures that are compared.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "core/ocp.hpp"
#include "solvers/precision.hpp"
#include "solvers/solve_result.hpp"

namespace hst {

// Per-solve limits every back end honours as far as its library allows.
struct SolveBudget {
  double max_wall_time_s = std::numeric_limits<double>::infinity();
  int max_iterations = std::numeric_limits<int>::max();
};

// A deadline on a counter that the caller drives, where no steady_clock
// runs: SysTick under QEMU, DWT CYCCNT on silicon. `now` counts up modulo
// mask + 1; the solve is past the deadline `budget` ticks after `start`
// (a budget below half the counter's period).
struct TickDeadline {
  std::uint32_t (*now)() = nullptr;  // none: no deadline
  std::uint32_t start = 0;
  std::uint32_t budget = 0;
  std::uint32_t mask = 0xFFFFFFFFu;

  bool past() const { return now != nullptr && ((now() - start) & mask) > budget; }
};

// The cost of each iteration on the caller's counter, for a target's
// worst-case bound (docs/embedded.md): the kernels mark each iteration's
// start and once more after the last, so that the marks' span is the
// iterations' whole cost and the rest of a solve its fixed part.
struct IterationProbe {
  std::uint32_t (*now)() = nullptr;
  std::uint32_t mask = 0xFFFFFFFFu;
  std::uint32_t last = 0, longest = 0, total = 0;  // ticks
  int marks = 0;

  void restart() { last = longest = total = 0, marks = 0; }
  void mark() {
    const std::uint32_t t = now();
    if (marks++ > 0) {
      const std::uint32_t span = (t - last) & mask;
      longest = span > longest ? span : longest;
      total += span;
    }
    last = t;
  }
};

// What solve() has resolved for the back end.
struct SolveRequest {
  using Clock = std::chrono::steady_clock;

  Eigen::VectorXd initial;  // the start, projected onto the box (see ZeroStart)
  InitialGuess start = InitialGuess::kZeros;
  int max_iterations = 1;          // the back end's own limit, clamped by the budget
  bool clamped_by_budget = false;  // the budget, not the option, set max_iterations
  Clock::time_point started;
  Clock::time_point deadline = Clock::time_point::max();  // none: max()
  TickDeadline ticks;  // a target's own deadline, beside the wall-time one
  IterationProbe* probe = nullptr;  // none: iterations not timed

  void mark_iteration() const {
    if (probe) probe->mark();
  }

  bool has_deadline() const { return deadline != Clock::time_point::max(); }
  bool past_deadline() const { return (has_deadline() && Clock::now() > deadline) || ticks.past(); }
  // What is left of the wall-time budget (infinite without one).
  double remaining_s() const;
};

// The zero start as a back end takes it: projected onto the box (u_M =
// eps_M), or literally u = 0 as the paper's listing has it (u_M outside its
// bound until its first update).
enum class ZeroStart { kProjected, kLiteral };

// The point a solve starts from: `guess` projected onto the box, or zeros
// as `zero_start` takes them (Solver::solve; the target harness alike).
inline Eigen::VectorXd start_point(const Ocp& ocp, const Eigen::VectorXd* guess,
                                   ZeroStart zero_start) {
  if (guess) return ocp.project(*guess);
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(ocp.num_variables());
  return zero_start == ZeroStart::kLiteral ? zeros : ocp.project(zeros);
}

class Solver {
 public:
  // `initial_guess` and `max_iterations` are the back end's own options: the
  // start it takes when given a guess, and its iteration limit. `precision`
  // is what it computes in: a single-precision answer's convergence claim
  // is judged in double against float's threshold (precision.hpp).
  Solver(std::string name, InitialGuess initial_guess, int max_iterations,
         ZeroStart zero_start = ZeroStart::kProjected, Precision precision = Precision::kDouble)
      : name_(std::move(name)),
        initial_guess_(initial_guess),
        max_iterations_(max_iterations),
        zero_start_(zero_start),
        precision_(precision) {}
  virtual ~Solver() = default;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  const std::string& name() const { return name_; }

  // `warm_start`, when given, is an initial guess of size 2N (already shifted
  // by the caller); whether it is used is the solver's initial_guess option.
  SolveResult solve(const Ocp& ocp, const std::optional<Eigen::VectorXd>& warm_start = std::nullopt,
                    const SolveBudget& budget = {});

 protected:
  // Fills u, status, native outcome and counts.
  virtual void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) = 0;

 private:
  void verify_claim(const Ocp& ocp, const Eigen::VectorXd& gradient, SolveResult& result) const;

  std::string name_;
  InitialGuess initial_guess_;
  int max_iterations_;
  ZeroStart zero_start_;
  Precision precision_;
};

}  // namespace hst
