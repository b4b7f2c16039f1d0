// Solver options as users type them: a YAML mapping read into the typed
// options struct of the solver named beside it (every key checked, then the
// values validated by building the solver once), and written back as JSON
// with every field, defaults included, for the run files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "solvers/registry.hpp"

namespace hst {

// `path` locates the solver's mapping in its file (for messages): an unknown
// solver is reported at `path.name_key`, an option at `path.options.KEY`
// with its line.
SolverOptions read_solver_options(const std::string& name, const YAML::Node& options,
                                  const std::string& path = "solver",
                                  const std::string& name_key = "name");

// {"name": ..., "options": {every field}}.
nlohmann::ordered_json to_json(const SolverOptions& options);

// read_solver_options, then make_solver: for tests and tools.
std::unique_ptr<Solver> make_solver(const std::string& name, const YAML::Node& options);

}  // namespace hst
