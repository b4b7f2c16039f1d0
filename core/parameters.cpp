#include "core/parameters.hpp"

#include <cmath>
#include <numbers>

#include "core/config_error.hpp"

namespace hst {

HstParameters rostock_like() {
  constexpr double kPi = std::numbers::pi;
  const double alpha_P_max = 18.0 * kPi / 180.0;
  const double alpha_M_max = 25.0 * kPi / 180.0;
  constexpr double kDisplacementPerRev = 28e-6;  // m^3, both units
  return HstParameters{
      .alpha_P_max = alpha_P_max,
      .V_P = kDisplacementPerRev / (2.0 * kPi * std::tan(alpha_P_max)),
      .alpha_M_max = alpha_M_max,
      .V_M = kDisplacementPerRev / (2.0 * kPi * std::sin(alpha_M_max)),
      .eps_M = 0.3,
      .C_H = 1.5e-12,
      .J_V = 0.2,
      .d_V = 0.03,
      .T_uP = 0.10,
      .T_uM = 0.15,
      .k_P = 1.0,
      .k_M = 1.0,
      .name = "rostock_like",
  };
}

double hydraulic_natural_frequency(const HstParameters& p, double alpha_M) {
  const double motor = p.V_M * std::sin(p.alpha_M_max * alpha_M);
  return motor * std::sqrt(2.0 / (p.C_H * p.J_V));
}

double hydraulic_damping_ratio(const HstParameters& p, double alpha_M) {
  return p.d_V / (2.0 * p.J_V * hydraulic_natural_frequency(p, alpha_M));
}

void validate(const HstParameters& parameters, std::string_view path_prefix) {
  for_each_parameter(parameters, [&](std::string_view key, double value) {
    const std::string path = std::string(path_prefix) + "." + std::string(key);
    if (!std::isfinite(value)) throw ConfigError(path, "must be finite");
    if (value <= 0.0) throw ConfigError(path, "must be positive");
  });
  if (parameters.eps_M >= 1.0) {
    throw ConfigError(std::string(path_prefix) + ".eps_M", "must lie in (0, 1)");
  }
  if (parameters.alpha_P_max >= std::numbers::pi / 2.0) {
    throw ConfigError(std::string(path_prefix) + ".alpha_P_max",
                      "must be below pi/2 (tan is singular there)");
  }
}

}  // namespace hst
