#include "solvers/coordinate_newton.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "core/config_error.hpp"

namespace hst {

namespace {
// Eq. 15 evaluates J at u_j +- Delta u: a step beyond a tenth of u_M's box
// (at most [0, 1]) differences across the box, not at the point.
constexpr double kMaxStep = 0.1;
}  // namespace

void CoordinateNewtonOptions::validate() const {
  if (sweeps < 1) throw ConfigError("sweeps", "must be at least 1");
  if (!(perturbation > 0.0)) throw ConfigError("perturbation", "must be positive");
  const double step = precision == Precision::kSingle
                          ? double(PrecisionTraits<float>::perturbation(perturbation))
                          : perturbation;
  if (!(step <= kMaxStep)) {
    throw ConfigError("perturbation", "gives eq. 15 a step of " + std::to_string(step) + " in " +
                                          std::string(to_string(precision)) +
                                          " precision, wider than 0.1 (a tenth of u_M's box)");
  }
  if (!(step_tolerance >= 0.0)) throw ConfigError("step_tolerance", "must not be negative");
}

struct CoordinateNewton::Storage {
  std::optional<CoordinateSweep<double>> in_double;
  std::optional<CoordinateSweep<float>> in_single;
  std::optional<BasicOcp<float>> single;
};

CoordinateNewton::CoordinateNewton(const CoordinateNewtonOptions& options)
    : Solver("coordinate_newton", options.initial_guess, options.sweeps, ZeroStart::kLiteral,
             options.precision),
      options_(options),
      storage_(std::make_unique<Storage>()) {
  options_.validate();
}

CoordinateNewton::~CoordinateNewton() = default;

namespace {

// The sweep in `slot`, made again only for another horizon.
template <typename T>
CoordinateSweep<T>& sweep_in(std::optional<CoordinateSweep<T>>& slot, int horizon,
                             const CoordinateNewtonOptions& options) {
  if (!slot || slot->horizon() != horizon) slot.emplace(sweep_for<T>(horizon, options));
  return *slot;
}

}  // namespace

template <typename T>
void run_sweeps(CoordinateSweep<T>& sweep, const BasicOcp<T>& ocp,
                const CoordinateNewtonOptions& options, const SolveRequest& request,
                SolveResult& result) {
  sweep.start(ocp, request.initial);
  result.status =
      request.clamped_by_budget ? SolveStatus::kIterationLimit : SolveStatus::kCompleted;
  const auto past_deadline = [&] { return request.past_deadline(); };
  // In T once: a float solve then compares no double in its sweeps.
  const T step_tolerance = T(options.step_tolerance);
  const bool tests_steps = step_tolerance > T(0);
  for (int i = 0; i < request.max_iterations; ++i) {
    request.mark_iteration();
    const T largest_move = sweep.run(past_deadline);
    ++result.iterations;
    if (sweep.stopped()) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
    if (tests_steps && largest_move <= step_tolerance) {
      result.status = SolveStatus::kConverged;
      break;
    }
    if (i + 1 < request.max_iterations && request.past_deadline()) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
  }
  request.mark_iteration();  // the last sweep's end
  // J overflowed T (or a model value was not finite): the sweeps kept u
  // finite, but they compared costs they could not represent.
  if (!std::isfinite(sweep.cost())) result.status = SolveStatus::kNumericalError;
  result.u = sweep.u().template cast<double>();
  const SweepCounts& counts = sweep.counts();
  result.cost_evaluations = counts.cost_evaluations;
  result.gradient_evaluations = counts.gradient_evaluations;
  result.hessian_evaluations = counts.hessian_evaluations;
  result.safeguarded_steps = counts.safeguarded_steps;
}

template void run_sweeps(CoordinateSweep<double>&, const BasicOcp<double>&,
                         const CoordinateNewtonOptions&, const SolveRequest&, SolveResult&);
template void run_sweeps(CoordinateSweep<float>&, const BasicOcp<float>&,
                         const CoordinateNewtonOptions&, const SolveRequest&, SolveResult&);

void CoordinateNewton::do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) {
  const int N = ocp.horizon();
  if (options_.precision == Precision::kSingle) {
    run_sweeps(sweep_in(storage_->in_single, N, options_),
               problem_in(storage_->single, ocp.definition()), options_, request, result);
  } else {
    run_sweeps(sweep_in(storage_->in_double, N, options_), ocp, options_, request, result);
  }
  result.message = std::string(to_string(result.status)) + " after " +
                   std::to_string(result.iterations) + " sweeps";
}

}  // namespace hst
