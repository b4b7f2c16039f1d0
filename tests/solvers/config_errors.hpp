// The ConfigError message a solver's construction gives, or "no error".
#pragma once

#include <string>

#include "config/solver_options_file.hpp"
#include "core/config_error.hpp"

namespace hst::testing_support {

inline std::string solver_error(const std::string& name, const std::string& options_yaml) {
  try {
    make_solver(name, YAML::Load(options_yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace hst::testing_support
