// One sweep of the paper's coordinate-wise Newton-Raphson method (III.B-C):
// for j = 1..2N in the order of eq. 14, the first and second derivative of J
// in u_j (central differences, eq. 15, or exact), then the projected Newton
// update of eq. 16.
//
// Central differences re-simulate only the part of the horizon the perturbed
// input affects: a change of the input at step k leaves x_0 .. x_k-1 and the
// first k-1 stage costs as they were.
//
// Safeguard, where eq. 16 is undefined: if the second derivative is not
// positive, the 1-D model is not convex and its minimum on the interval lies
// on a bound, so the bound in the descent direction is tried and kept only if
// it lowers J; if a derivative is not finite, u_j is left unchanged. Either
// way the iterate stays finite and feasible, and the step is counted.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "core/enum_names.hpp"
#include "core/inline.hpp"
#include "core/ocp.hpp"

namespace hst {

enum class DerivativeSource { kCentralDifference, kExact };

inline constexpr EnumNames<DerivativeSource, 2> kDerivativeSourceNames{
    {{DerivativeSource::kCentralDifference, "central_difference"},
     {DerivativeSource::kExact, "exact"}}};

struct SweepCounts {
  int cost_evaluations = 0;  // a partial re-simulation of the horizon counts as one
  int gradient_evaluations = 0;
  int hessian_evaluations = 0;
  int safeguarded_steps = 0;
};

// In the real type T of its BasicOcp<T>: double, or float for single precision.
template <typename T>
class CoordinateSweep {
 public:
  using Vector = VectorOf<T>;
  // Storage for OCPs of one horizon, allocated here and nowhere after:
  // a controller builds it once and sweeps sample after sample.
  CoordinateSweep(int horizon, DerivativeSource derivatives, T perturbation);
  int horizon() const { return N_; }

  // A new problem (of this horizon) from `initial`; the counts restart.
  // `ocp` must outlive the sweeps.
  void start(const BasicOcp<T>& ocp, const Eigen::VectorXd& initial);
  const Vector& u() const { return u_; }

  // One pass over all 2N elements; returns the largest change of any u_j.
  // `stop` is asked every kCoordinatesBetweenStopChecks elements: a long
  // horizon's sweep ends early (at a point no worse than it started) when it
  // returns true, so a wall-time budget holds inside a sweep too.
  T run(const std::function<bool()>& stop = {});
  bool stopped() const { return stopped_; }
  static constexpr int kCoordinatesBetweenStopChecks = 16;

  T cost() const { return prefix_cost_[N_] + input_rate_cost_; }
  const SweepCounts& counts() const { return counts_; }

 private:
  // Flattened where declared: on a template, GCC reads the attribute there.
  HST_FLATTEN void recompute_from(int k);
  // J with element j of U set to `first`, and to `second`; the rest as is.
  HST_FLATTEN std::array<T, 2> costs_with(int j, T first, T second) const;
  int step_of(int j) const { return j < N_ ? j + 1 : j - N_ + 1; }
  // The input-rate term with element j of U set to `value` (ocp.hpp): only
  // the increments into and out of step k change.
  T input_rate_cost_with(int j, T value) const;
  T input_rate_terms_of(int j, T value) const;
  // The horizon the exact-derivative storage is sized for (0: not needed).
  int exact_size() const { return derivatives_ == DerivativeSource::kExact ? N_ : 0; }

  const BasicOcp<T>* ocp_ = nullptr;
  DerivativeSource derivatives_;
  bool stopped_ = false;
  T perturbation_;
  int N_;
  Vector u_;                                                // the iterate
  std::vector<typename BasicOcp<T>::template Point<T>> x_;  // x_0 .. x_N for the current u
  std::vector<T> prefix_cost_;                              // sum of the first k stage costs
  T input_rate_cost_ = 0;                                   // the input-rate term for the current u
  // For exact derivatives, sized once (empty with central differences).
  BasicOcpWorkspace<T> workspace_;
  Vector gradient_;
  MatrixOf<T> hessian_;
  SweepCounts counts_;
};

extern template class CoordinateSweep<double>;
extern template class CoordinateSweep<float>;

}  // namespace hst
