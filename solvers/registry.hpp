// Solvers by name. Each back end is one alternative of SolverOptions (its
// typed options struct) and one entry here: its name, a summary and what it
// can do. config/ reads the options from YAML; make_solver builds the solver,
// validating the options.
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <variant>

#include "solvers/ceres_solver.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlopt_solver.hpp"
#include "solvers/projected_newton/projected_newton.hpp"
#include "solvers/solver.hpp"

namespace hst {

using SolverOptions = std::variant<CoordinateNewtonOptions, ProjectedNewtonOptions, IpoptOptions,
                                   NloptOptions, CeresOptions>;

struct SolverCapabilities {
  // Two solvers of this kind may solve at the same time in different threads.
  // Ipopt with MUMPS may not: MUMPS keeps global state.
  bool reentrant = true;
};

struct SolverEntry {
  std::string_view name;
  std::string_view summary;
  SolverCapabilities capabilities;
  // The option that limits its iterations, which an `iterations` sweep sets.
  std::string_view iteration_option;
  SolverOptions defaults;  // the alternative this entry builds, with its defaults
};

std::span<const SolverEntry> registered_solvers();

// nullptr for an unknown name.
const SolverEntry* find_solver(std::string_view name);
// The entry of the back end these options are for.
const SolverEntry& solver_entry(const SolverOptions& options);

// Throws ConfigError naming the option when the options are invalid.
std::unique_ptr<Solver> make_solver(const SolverOptions& options);

}  // namespace hst
