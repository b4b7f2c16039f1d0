// The paper's optimiser (III.B-C): sweeps of coordinate-wise Newton-Raphson
// steps over the 2N stacked inputs in the order of eq. 14, first and second
// derivative by central differences (eq. 15) or exactly, each update
// projected onto the bounds (eq. 16).
//
// Safeguard (where the plain step of eq. 16 is undefined): if the second
// derivative is not positive, the 1-D model is not convex and its minimum on
// the interval lies on a bound, so the bound in the descent direction is tried
// and kept only if it lowers J; if a derivative is not finite, the coordinate
// is left unchanged. Either way the iterate stays finite and feasible, and
// SolveResult::safeguarded_steps counts it.
#pragma once

#include <memory>

#include "solvers/solver.hpp"
#include "solvers/yaml_map.hpp"

namespace hst {

enum class DerivativeSource { kCentralDifference, kExact };
enum class InitialGuess { kZeros, kWarmStart };

inline constexpr EnumNames<DerivativeSource, 2> kDerivativeSourceNames{
    {{DerivativeSource::kCentralDifference, "central_difference"},
     {DerivativeSource::kExact, "exact"}}};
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
