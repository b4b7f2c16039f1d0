// One-step discretisations of x' = f(x) over a sampling interval Ts with the
// input held: explicit Euler, Euler-Heun (predictor-corrector, eq. 12-13, and
// eq. 22-23 for the estimator) and classical fourth-order Runge-Kutta. Generic
// in the state vector type, so the same code serves the four-state model, the
// six-state estimator model and automatic differentiation scalars.
#pragma once

#include "core/enum_names.hpp"

namespace hst {

enum class Discretisation { kEuler, kHeun, kRk4 };

inline constexpr EnumNames<Discretisation, 3> kDiscretisationNames{
    {{Discretisation::kEuler, "euler"},
     {Discretisation::kHeun, "heun"},
     {Discretisation::kRk4, "rk4"}}};

inline std::string_view to_string(Discretisation d) { return enum_name(kDiscretisationNames, d); }

// `k1` is f(x), which callers often have already.
// `Ts` is double, or float for a model evaluated in single precision.
template <typename Vector, typename Rhs, typename Real>
Vector integrate_step(Discretisation method, const Rhs& f, const Vector& x, const Vector& k1,
                      Real Ts) {
  // Step sizes as the vector's scalar: nested AD scalars do not mix with double.
  using Scalar = typename Vector::Scalar;
  const Scalar h(Ts), half(Real(0.5) * Ts), sixth(Ts / Real(6)), two(Real(2));
  switch (method) {
    case Discretisation::kEuler:
      return x + h * k1;
    case Discretisation::kHeun: {
      const Vector x_bar = x + h * k1;    // eq. 13
      return x + half * (k1 + f(x_bar));  // eq. 12
    }
    case Discretisation::kRk4: {
      const Vector k2 = f(Vector(x + half * k1));
      const Vector k3 = f(Vector(x + half * k2));
      const Vector k4 = f(Vector(x + h * k3));
      return x + sixth * (k1 + two * k2 + two * k3 + k4);
    }
  }
  return x;  // unreachable: every enumerator is handled above
}

template <typename Vector, typename Rhs, typename Real>
Vector integrate_step(Discretisation method, const Rhs& f, const Vector& x, Real Ts) {
  return integrate_step(method, f, x, Vector(f(x)), Ts);
}

}  // namespace hst
