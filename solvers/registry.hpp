// Solvers by name: a factory per back end that reads (and so validates) its
// options from a YAML mapping. Unknown names and unknown or ill-typed options
// are ConfigErrors naming the YAML path.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "solvers/solver.hpp"
#include "config/yaml_map.hpp"

namespace hst {

using SolverFactory = std::unique_ptr<Solver> (*)(YamlMap& options);

struct SolverEntry {
  std::string_view name;
  std::string_view summary;
  SolverFactory make;
};

std::span<const SolverEntry> registered_solvers();

// `path` locates the solver's mapping in its file (for messages); its
// options are read from `options` as `path.options`, and `path.name_key`
// names the solver.
std::unique_ptr<Solver> make_solver(const std::string& name, const YAML::Node& options,
                                    const std::string& path = "solver",
                                    const std::string& name_key = "name");

}  // namespace hst
