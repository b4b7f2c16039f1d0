// The paper's optimiser (III.B-C): i_max sweeps of coordinate-wise
// Newton-Raphson updates (coordinate_sweep.hpp: eq. 15-16 and the safeguard),
// from the paper's zero start or a warm start, with an optional early stop on
// step size, within the solve budget.
#pragma once

#include <memory>

#include "solvers/coordinate_sweep.hpp"
#include "solvers/solver.hpp"
#include "config/yaml_map.hpp"

namespace hst {

enum class InitialGuess { kZeros, kWarmStart };

inline constexpr EnumNames<InitialGuess, 2> kInitialGuessNames{
    {{InitialGuess::kZeros, "zeros"}, {InitialGuess::kWarmStart, "warm_start"}}};

struct CoordinateNewtonOptions {
  int sweeps = 10;             // i_max
  double perturbation = 1e-4;  // Delta u of eq. 15
  DerivativeSource derivatives = DerivativeSource::kCentralDifference;
  // kZeros is the paper's u_opt = 0 (u_M infeasible until its first update);
  // kWarmStart uses the caller's guess, and falls back to zeros without one.
  InitialGuess initial_guess = InitialGuess::kZeros;
  // Stop early once no coordinate moved more than this in a sweep (0: off).
  double step_tolerance = 0.0;
};

class CoordinateNewton final : public Solver {
 public:
  explicit CoordinateNewton(CoordinateNewtonOptions options);
  const CoordinateNewtonOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start, const SolveBudget& budget,
                SolveResult& result) override;

 private:
  CoordinateNewtonOptions options_;
};

std::unique_ptr<Solver> make_coordinate_newton(YamlMap& options);

}  // namespace hst
