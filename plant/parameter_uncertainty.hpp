// System uncertainty for robustness studies: the plant's parameter set
// differs from the controller's. Either a named perturbation (fixed relative
// factors) or random draws, each parameter scaled by 1 + s u with u uniform in
// [-1, 1], s its spread and the draws fixed by a seed (docs/parameters.md,
// "Parameter uncertainty").
#pragma once

#include <map>
#include <string>

#include "core/parameters.hpp"

namespace hst {

struct ParameterUncertainty {
  // "none", a named perturbation (see named_perturbations()) or "random".
  std::string kind = "none";
  std::map<std::string, double> spread;  // for "random": relative spread per parameter
  unsigned seed = 1;
};

// Relative factors of the named perturbations, by name.
const std::map<std::string, std::map<std::string, double>>& named_perturbations();

// The spread docs/parameters.md suggests: C_H and d_V by 40 %, J_V and the
// actuator time constants by 20 %.
std::map<std::string, double> suggested_spread();

// The perturbed set; its name records what was done. Throws ConfigError
// (path "uncertainty") for an unknown name or parameter, or a factor that
// leaves a parameter invalid.
HstParameters perturbed(const HstParameters& nominal, const ParameterUncertainty& uncertainty);

}  // namespace hst
