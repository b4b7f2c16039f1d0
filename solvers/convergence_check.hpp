// How hstbench tells a converged point from a premature stop, whatever the
// back end (docs/solvers.md, "Verified convergence"). Both measures are
// scale-invariant: they do not change when J is multiplied by a constant.
//
// - The stationarity: ||P(u - g / |J|) - u||_inf, the projected-gradient step
//   of J / |J|. Zero exactly at a first-order stationary point of the box.
// - The verification: the largest decrease of J, relative to |J|, found along
//   two arcs from u: the projected-gradient arc P(u - t g) at the step
//   lengths ||t g||_inf = 2^-k, and the projected Newton arc P(u + 2^-k d),
//   d the Newton step on the variables not held at a bound (the exact
//   Hessian's eigenvalues made positive), k = 0 .. kVerificationSteps - 1. A
//   `converged` claim stands when that decrease is at most kVerifiedDecrease;
//   otherwise it is refuted (`not_converged`). The gradient arc alone misses
//   stops in long, flat valleys (where J is badly conditioned, as with the
//   paper's weights); the Newton arc does not.
#pragma once

#include <Eigen/Core>

#include "core/ocp.hpp"
#include "solvers/stationarity_check.hpp"

namespace hst {

// In T, on BasicOcp<T>: double for every answer the framework judges; float
// inside a single-precision solver, which checks its own stops so.
template <typename T>
T stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u, const VectorOf<T>& gradient, T cost);

// The check's outcome (stationarity_check.hpp) with the point it found.
template <typename T>
struct BasicVerificationResult : CheckOutcome<T> {
  VectorOf<T> best_point;  // the point of the decrease (u if none)
};
using VerificationResult = BasicVerificationResult<double>;

// StationarityCheck (stationarity_check.hpp) on storage of its own.
// `threshold` is kVerifiedDecrease, or a precision's own (precision.hpp).
template <typename T>
BasicVerificationResult<T> verify_stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u,
                                               const VectorOf<T>& gradient, T cost,
                                               T threshold = T(kVerifiedDecrease));

}  // namespace hst
