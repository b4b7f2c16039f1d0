#include "plant/parameter_uncertainty.hpp"

#include <random>

#include "core/config_error.hpp"
#include "core/text.hpp"

namespace hst {
namespace {

HstParameters scaled(const HstParameters& nominal, const std::map<std::string, double>& factors,
                     const std::string& path) {
  HstParameters p = nominal;
  std::size_t used = 0;
  for_each_parameter(p, [&](const char* key, double& value) {
    if (const auto it = factors.find(key); it != factors.end()) {
      value *= it->second;
      ++used;
    }
  });
  if (used != factors.size()) {
    for (const auto& entry : factors) {
      const std::string& key = entry.first;  // clang 14 captures no structured binding
      bool known = false;
      for_each_parameter(p, [&](const char* name, double&) { known = known || key == name; });
      if (!known) throw ConfigError(path + "." + key, "is not a model parameter");
    }
  }
  validate(p, path);
  return p;
}

}  // namespace

const std::map<std::string, std::map<std::string, double>>& named_perturbations() {
  // The corners of suggested_spread() that make the plant harder to control
  // than the model: softer oil column, more damping, heavier, slower actuators.
  static const std::map<std::string, std::map<std::string, double>> named = {
      {"stiff_light", {{"C_H", 0.6}, {"d_V", 0.6}, {"J_V", 0.8}, {"T_uP", 0.8}, {"T_uM", 0.8}}},
      {"soft_heavy", {{"C_H", 1.4}, {"d_V", 1.4}, {"J_V", 1.2}, {"T_uP", 1.2}, {"T_uM", 1.2}}},
  };
  return named;
}

std::map<std::string, double> suggested_spread() {
  return {{"C_H", 0.4}, {"d_V", 0.4}, {"J_V", 0.2}, {"T_uP", 0.2}, {"T_uM", 0.2}};
}

HstParameters perturbed(const HstParameters& nominal, const ParameterUncertainty& uncertainty) {
  const std::string& kind = uncertainty.kind;
  if (kind == "none") return nominal;
  std::map<std::string, double> factors;
  if (kind == "random") {
    std::mt19937 rng(uncertainty.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (const auto& [key, spread] : uncertainty.spread) {
      if (!(spread >= 0.0 && spread < 1.0)) {
        throw ConfigError("uncertainty.spread." + key, "must lie in [0, 1)");
      }
      factors[key] = 1.0 + spread * unit(rng);
    }
  } else if (const auto it = named_perturbations().find(kind); it != named_perturbations().end()) {
    factors = it->second;
  } else {
    std::string names = "none, random";
    for (const auto& [name, unused] : named_perturbations()) names += ", " + name;
    throw ConfigError("uncertainty",
                      "unknown perturbation '" + shortened(kind) + "'; available: " + names);
  }
  HstParameters p = scaled(nominal, factors, "uncertainty");
  p.name = nominal.name + "+" + kind +
           (kind == "random" ? "(seed " + std::to_string(uncertainty.seed) + ")" : "");
  return p;
}

}  // namespace hst
