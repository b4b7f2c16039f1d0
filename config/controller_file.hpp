// Reading a controller (configs/README.md) from its YAML mapping. The
// solver's options are checked by building the solver, so a typo fails when
// the file is read.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "experiments/controller.hpp"

namespace hst {

// The cost weights default to the paper's for `objective` (the scenario's).
Controller parse_controller(const YAML::Node& node, const std::string& path, Objective objective);

}  // namespace hst
