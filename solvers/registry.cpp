#include "solvers/registry.hpp"

#include <vector>

namespace hst {

std::span<const SolverEntry> registered_solvers() {
  static const std::vector<SolverEntry> entries{
      {"coordinate_newton",
       "the paper's coordinate-wise Newton-Raphson method (III.B-C, eq. 15-16)",
       {},
       "sweeps",
       CoordinateNewtonOptions{}},
      {"projected_newton",
       "projected Newton, exact or Gauss-Newton Hessian, Armijo search (Bertsekas 1982)",
       {},
       "max_iterations",
       ProjectedNewtonOptions{}},
      {"ipopt",
       "Ipopt interior point, exact or limited-memory Hessian",
       {.reentrant = false},
       "max_iterations",
       IpoptOptions{}},
      {"nlopt",
       "NLopt, any bound-constrained algorithm by name (option algorithm)",
       {},
       "maxeval",
       NloptOptions{}},
      {"ceres",
       "Ceres Solver on the stage residuals, bounded trust region (Levenberg-Marquardt, dogleg)",
       {},
       "max_num_iterations",
       CeresOptions{}},
  };
  return entries;
}

const SolverEntry* find_solver(std::string_view name) {
  for (const SolverEntry& entry : registered_solvers()) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

const SolverEntry& solver_entry(const SolverOptions& options) {
  for (const SolverEntry& entry : registered_solvers()) {
    if (entry.defaults.index() == options.index()) return entry;
  }
  throw std::logic_error("a SolverOptions alternative without a registry entry");
}

std::unique_ptr<Solver> make_solver(const SolverOptions& options) {
  return std::visit(
      [](const auto& o) -> std::unique_ptr<Solver> {
        return std::make_unique<typename std::decay_t<decltype(o)>::Solver>(o);
      },
      options);
}

}  // namespace hst
