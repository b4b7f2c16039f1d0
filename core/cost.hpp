// Stage cost of the NMPC objective: eq. 10 / eq. 17 for velocity tracking,
// eq. 29 with the hydraulic torque of eq. 30 for torque tracking. Term 2 is
// the pressure rate (eq. 17, 29; default) or the pressure level (eq. 10 as
// printed), in bar (default) or Pa; see docs/parameters.md for why.
#pragma once

#include <array>
#include <cmath>

#include "core/enum_names.hpp"
#include "core/model.hpp"

namespace hst {

enum class Objective { kVelocity, kTorque };
enum class PressureTerm { kRate, kLevel };
enum class PressureUnit { kBar, kPa };

inline constexpr EnumNames<Objective, 2> kObjectiveNames{
    {{Objective::kVelocity, "velocity"}, {Objective::kTorque, "torque"}}};
inline constexpr EnumNames<PressureTerm, 2> kPressureTermNames{
    {{PressureTerm::kRate, "rate"}, {PressureTerm::kLevel, "level"}}};
inline constexpr EnumNames<PressureUnit, 2> kPressureUnitNames{
    {{PressureUnit::kBar, "bar"}, {PressureUnit::kPa, "Pa"}}};

inline std::string_view to_string(Objective o) { return enum_name(kObjectiveNames, o); }
inline std::string_view to_string(PressureTerm t) { return enum_name(kPressureTermNames, t); }
inline std::string_view to_string(PressureUnit u) { return enum_name(kPressureUnitNames, u); }

template <typename T>
struct BasicCostWeights {
  T w1;  // tracking error
  T w2;  // pressure rate or level
  T w3;  // motor angle away from full displacement
  T w4;  // pump angle away from p
  T p;   // pump angle set point in [0, 1]
  // Beyond the paper: the input-rate term sum_k w_du_M (u_M,k - u_M,k-1)^2 +
  // w_du_P (u_P,k - u_P,k-1)^2 over the horizon, u_0 the input applied at the
  // previous sample (OcpDefinition::previous_input). The standard penalty on
  // input moves; 0 (off) reproduces the paper's J.
  T w_du_M = 0;
  T w_du_P = 0;

  bool operator==(const BasicCostWeights&) const = default;

  template <typename U>
  BasicCostWeights<U> cast() const {
    return {U(w1), U(w2), U(w3), U(w4), U(p), U(w_du_M), U(w_du_P)};
  }
};
using CostWeights = BasicCostWeights<double>;

// The paper's simulation weights: V.A.1 (velocity), V.A.2 (torque).
CostWeights paper_simulation_weights(Objective objective);

template <typename T>
struct BasicCostOptions {
  Objective objective = Objective::kVelocity;
  BasicCostWeights<T> weights = paper_simulation_weights(Objective::kVelocity).cast<T>();
  PressureTerm pressure_term = PressureTerm::kRate;
  PressureUnit pressure_unit = PressureUnit::kBar;

  bool operator==(const BasicCostOptions&) const = default;

  template <typename U>
  BasicCostOptions<U> cast() const {
    return {objective, weights.template cast<U>(), pressure_term, pressure_unit};
  }
  // What term 2 is multiplied by: 1e-5 for bar.
  T pressure_scale() const { return pressure_unit == PressureUnit::kBar ? T(1e-5) : T(1); }
};
using CostOptions = BasicCostOptions<double>;

// The four errors that V weighs (eq. 10, 17, 29): tracking, pressure rate
// (or level), motor angle away from full displacement, pump angle away from p.
template <typename Scalar, typename T>
std::array<Scalar, 4> stage_errors(const BasicCostOptions<T>& c, const BasicModelCoefficients<T>& m,
                                   const BasicExogenous<T>& e, const State<Scalar>& x,
                                   const Displacements<Scalar>& d, RealOf<T> reference) {
  const T pressure_scale = c.pressure_scale();
  const Scalar tracked =
      c.objective == Objective::kVelocity ? Scalar(x[kOmegaM]) : hydraulic_torque(m, x, d);
  const Scalar pressure = c.pressure_term == PressureTerm::kRate
                              ? pressure_rate(m, x, d, e.omega_P, e.q_U)
                              : Scalar(x[kPressure]);
  return {reference - tracked, pressure_scale * pressure, T(1) - x[kAlphaM],
          c.weights.p - x[kAlphaP]};
}

// V(x, r): one stage of J, a function of the state alone (the pressure rate
// of eq. 9 row 3 needs no input).
template <typename Scalar, typename T>
Scalar stage_cost(const BasicCostOptions<T>& c, const BasicModelCoefficients<T>& m,
                  const BasicExogenous<T>& e, const State<Scalar>& x,
                  const Displacements<Scalar>& d, RealOf<T> reference) {
  const std::array<Scalar, 4> r = stage_errors(c, m, e, x, d, reference);
  const BasicCostWeights<T>& w = c.weights;
  return w.w1 * r[0] * r[0] + w.w2 * r[1] * r[1] + w.w3 * r[2] * r[2] + w.w4 * r[3] * r[3];
}

// V as a sum of squares, V = |rho|^2 with rho_i = sqrt(w_i) e_i: the stage's
// residuals for least-squares solvers (Gauss-Newton, Ceres).
template <typename Scalar, typename T>
Eigen::Matrix<Scalar, 4, 1> stage_residuals(const BasicCostOptions<T>& c,
                                            const BasicModelCoefficients<T>& m,
                                            const BasicExogenous<T>& e, const State<Scalar>& x,
                                            const Displacements<Scalar>& d, RealOf<T> reference) {
  const std::array<Scalar, 4> r = stage_errors(c, m, e, x, d, reference);
  const BasicCostWeights<T>& w = c.weights;
  return {std::sqrt(w.w1) * r[0], std::sqrt(w.w2) * r[1], std::sqrt(w.w3) * r[2],
          std::sqrt(w.w4) * r[3]};
}

}  // namespace hst
