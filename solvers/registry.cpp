#include "solvers/registry.hpp"

#include <array>
#include <vector>

#include "solvers/coordinate_newton.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/nlopt_solver.hpp"
#include "solvers/projected_newton.hpp"

namespace hst {
namespace {

constexpr std::array kSolvers{
    SolverEntry{"coordinate_newton",
                "the paper's coordinate-wise Newton-Raphson method (III.B-C, eq. 15-16)",
                &make_coordinate_newton},
    SolverEntry{"projected_newton",
                "projected Newton with the exact Hessian and Armijo search (Bertsekas 1982)",
                &make_projected_newton},
    SolverEntry{"ipopt", "Ipopt interior point, exact or limited-memory Hessian", &make_ipopt},
    SolverEntry{"nlopt", "NLopt, any bound-constrained algorithm by name (option algorithm)",
                &make_nlopt},
};

}  // namespace

std::span<const SolverEntry> registered_solvers() { return kSolvers; }

std::unique_ptr<Solver> make_solver(const std::string& name, const YAML::Node& options,
                                    const std::string& path, const std::string& name_key) {
  std::vector<std::string> names;
  for (const SolverEntry& entry : kSolvers) {
    if (entry.name == name) {
      YamlMap reader(options, path + ".options");
      std::unique_ptr<Solver> solver = entry.make(reader);
      reader.finish();
      return solver;
    }
    names.emplace_back(entry.name);
  }
  std::string message = "unknown solver '" + name + "'";
  const std::string suggestion = closest_match(name, names);
  if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  message += "; available:";
  for (const std::string& n : names) message += " " + n;
  throw ConfigError(path + "." + name_key, message);
}

}  // namespace hst
