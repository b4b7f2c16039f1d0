// Physical parameters of the HST model (eq. 1-9) and the named default set.
// The rig's true values are unpublished: `rostock_like` is an assumed,
// physically plausible set (see docs/parameters.md and the README).
#pragma once

#include <string>
#include <string_view>

namespace hst {

struct HstParameters {
  double alpha_P_max;  // rad, swash-plate limit
  double V_P;          // m^3/rad, pump displacement constant (eq. 3)
  double alpha_M_max;  // rad, bent-axis limit
  double V_M;          // m^3/rad, motor displacement constant (eq. 5)
  double eps_M;        // -, minimum normalised motor angle and input
  double C_H;          // m^3/Pa, hydraulic capacitance (eq. 6)
  double J_V;          // kg m^2, inertia (eq. 8)
  double d_V;          // N m s/rad, viscous damping (eq. 8)
  double T_uP;         // s, pump actuator lag (eq. 7)
  double T_uM;         // s, motor actuator lag (eq. 7)
  double k_P;          // -, pump actuator gain (eq. 7)
  double k_M;          // -, motor actuator gain (eq. 7)
  std::string name;    // the set these values came from, "+overrides" if edited

  bool operator==(const HstParameters&) const = default;  // the name too
};

HstParameters rostock_like();

// The undamped natural frequency (rad/s) of the pressure/speed pair of eq. 9
// linearised at a motor setting alpha_M: d(dp)/dt = -2 V_M sin(.) omega / C_H
// and d(omega)/dt = V_M sin(.) dp / J_V give omega_n^2 = 2 (V_M sin(.))^2 /
// (C_H J_V). At the full motor setting it is the fastest mode the
// discretisations of Table I must follow (near 11.5 rad/s for rostock_like).
double hydraulic_natural_frequency(const HstParameters& parameters, double alpha_M = 1.0);

// The damping ratio of that mode. Eq. 9's pair has no pressure-proportional
// leakage, so its characteristic polynomial is s^2 + (d_V / J_V) s +
// omega_n^2 and zeta = d_V / (2 J_V omega_n) (about 0.0065 for
// rostock_like: nearly undamped). Euler's one-step amplification
// |1 + lambda Ts| of that mode exceeds 1 whenever zeta < omega_n Ts / 2.
double hydraulic_damping_ratio(const HstParameters& parameters, double alpha_M = 1.0);

// Throws ConfigError naming `path_prefix.key` for the first invalid value:
// non-finite or non-positive physical values, eps_M outside (0, 1).
void validate(const HstParameters& parameters, std::string_view path_prefix);

// Calls `visit(key, member)` for every numeric parameter, in table order, so
// that loading, validation and printing share one list of names.
template <typename Parameters, typename Visitor>
void for_each_parameter(Parameters& p, Visitor&& visit) {
  visit("alpha_P_max", p.alpha_P_max);
  visit("V_P", p.V_P);
  visit("alpha_M_max", p.alpha_M_max);
  visit("V_M", p.V_M);
  visit("eps_M", p.eps_M);
  visit("C_H", p.C_H);
  visit("J_V", p.J_V);
  visit("d_V", p.d_V);
  visit("T_uP", p.T_uP);
  visit("T_uM", p.T_uM);
  visit("k_P", p.k_P);
  visit("k_M", p.k_M);
}

}  // namespace hst
