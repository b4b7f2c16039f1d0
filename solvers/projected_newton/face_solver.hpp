// The face step's linear algebra behind one interface, and the face it solves on.
//
// The Newton step on one face of the box, (H_FF + tau I) p = r over the free
// variables F, the held ones fixed, on the model's Hessian H. Two solvers
// share this interface, one chosen per horizon: DenseFaceSolver (a Cholesky
// factorisation of the dense reduced Hessian, O(N^3)) and RiccatiFaceSolver
// (a Riccati recursion over the Hessian's stage form, O(N)). Storage holds at
// most kMax entries per side: fixed capacity for small horizons (no heap at
// all), dynamic otherwise.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/ocp.hpp"

namespace hst::projected_newton {

template <typename T, int kMax>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMax, 1>;
template <typename T, int kMax>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
template <int kMax>
using Indices = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMax, 1>;

// A face of the box: held[i] nonzero where variable i is held at a bound;
// free lists the other free_count variables in order.
template <int kMax>
struct Face {
  explicit Face(int n) : held(Indices<kMax>::Zero(n)), free(n) {}

  // Lists the variables not held in `free`.
  void list_free() {
    free_count = 0;
    for (int i = 0; i < held.size(); ++i) {
      if (!held[i]) free[free_count++] = i;
    }
  }

  Indices<kMax> held;
  Indices<kMax> free;
  int free_count = 0;
};

// Growths of tau (times 4 each) before the safeguard gives up: from 1e-8 of
// the largest pivot, 64 reach 3e30 of it, past any finite H's need (its
// order times 2N); only an overflowing H exhausts them.
inline constexpr int kMaxRegularisations = 64;

template <typename T, int kMax>
class Evaluator;

template <typename T, int kMax>
class FaceSolver {
 public:
  virtual ~FaceSolver() = default;

  // J and g at u through the evaluator, and H there (of `kind`) as the
  // model from now on.
  virtual T evaluate_model(Evaluator<T, kMax>& evaluator, const Vector<T, kMax>& u,
                           Vector<T, kMax>& g, HessianKind kind) = 0;
  // Whether the model is finite.
  virtual bool is_finite() const = 0;
  // out = H v.
  virtual void multiply(const Vector<T, kMax>& v, Vector<T, kMax>& out) = 0;
  // The smallest tau of the safeguard's sequence for which H_FF + tau I is
  // positive definite on the face, that factorisation kept for solve().
  // None after kMaxRegularisations growths.
  virtual std::optional<T> regularise(const Face<kMax>& face) = 0;
  // Factorises H_FF + tau I on the face; false where it is not positive
  // definite.
  virtual bool factorise(const Face<kMax>& face, T tau) = 0;
  // rhs <- (H_FF + tau I)^-1 rhs on its first free_count entries (free
  // order), with the last successful factorisation.
  virtual void solve(const Face<kMax>& face, Vector<T, kMax>& rhs) = 0;
  // An upper bound on 1 / lambda_min of H_FF scaled to a unit diagonal,
  // from the last factorisation (on `face`, with tau = 0): what bounds the
  // rounding error of a Cholesky step (Higham, Thm. 10.4, error in the
  // scaled matrix). Infinity where the solver gives none.
  virtual T scaled_inverse_bound(const Face<kMax>& face) = 0;
};

}  // namespace hst::projected_newton
