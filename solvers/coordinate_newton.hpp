// The paper's optimiser (III.B-C): i_max sweeps of coordinate-wise
// Newton-Raphson updates (coordinate_sweep.hpp: eq. 15-16 and the safeguard),
// from the paper's zero start or a warm start, with an optional early stop on
// step size, within the solve budget.
#pragma once

#include <memory>

#include "solvers/coordinate_sweep.hpp"
#include "solvers/solver.hpp"

namespace hst {

class CoordinateNewton;

struct CoordinateNewtonOptions {
  using Solver = CoordinateNewton;

  int sweeps = 10;             // i_max
  double perturbation = 1e-4;  // Delta u of eq. 15
  DerivativeSource derivatives = DerivativeSource::kCentralDifference;
  // kZeros is the paper's u_opt = 0 (u_M infeasible until its first update).
  InitialGuess initial_guess = InitialGuess::kZeros;
  // Stop early once no coordinate moved more than this in a sweep (0: off).
  double step_tolerance = 0.0;
  // single: the sweeps in float on BasicOcp<float>, the perturbation scaled
  // by (eps_float / eps_double)^(1/4) (precision.hpp); the answer is judged
  // in double like every other.
  Precision precision = Precision::kDouble;

  // Every field by the name a user types (config/ reads and writes them).
  template <typename Visitor>
  void visit_fields(Visitor& v) {
    v.field("sweeps", sweeps);
    v.field("perturbation", perturbation);
    v.field("derivatives", derivatives, kDerivativeSourceNames);
    v.field("initial_guess", initial_guess, kInitialGuessNames);
    v.field("step_tolerance", step_tolerance);
    v.field("precision", precision, kPrecisionNames);
  }
  // Throws ConfigError naming the field.
  void validate() const;
};

class CoordinateNewton final : public Solver {
 public:
  explicit CoordinateNewton(const CoordinateNewtonOptions& options);
  ~CoordinateNewton() override;
  const CoordinateNewtonOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  struct Storage;  // the sweeps and the float problem, kept from solve to solve
  CoordinateNewtonOptions options_;
  std::unique_ptr<Storage> storage_;
};

// A sweep for OCPs of `horizon` in T, with eq. 15's step for T (precision.hpp).
template <typename T>
CoordinateSweep<T> sweep_for(int horizon, const CoordinateNewtonOptions& options) {
  return CoordinateSweep<T>(horizon, options.derivatives,
                            PrecisionTraits<T>::perturbation(options.perturbation));
}

// The sweeps of one solve in T on `sweep` (of the OCP's horizon), from
// request.initial, with the counts and the status in `result` (result.u
// the answer, in double; no allocation when it already has 2N entries): the
// kernel a controller runs, without the framework's measurements around it.
template <typename T>
void run_sweeps(CoordinateSweep<T>& sweep, const BasicOcp<T>& ocp,
                const CoordinateNewtonOptions& options, const SolveRequest& request,
                SolveResult& result);

extern template void run_sweeps(CoordinateSweep<double>&, const BasicOcp<double>&,
                                const CoordinateNewtonOptions&, const SolveRequest&, SolveResult&);
extern template void run_sweeps(CoordinateSweep<float>&, const BasicOcp<float>&,
                                const CoordinateNewtonOptions&, const SolveRequest&, SolveResult&);

}  // namespace hst
