#include "config/controller_file.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"
#include "config/yaml_map.hpp"
#include "embedded/instance_blob.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

// What a target's firmware runs (embedded/controller.cpp): projected_newton
// or coordinate_newton, of these options alone (the rest at their
// defaults), at a horizon its storage holds; a wall-time budget is
// projected_newton's deadline on the target's clock (the sweeps have none).
// The reason it cannot, or "".
std::string why_not_on_target(const Controller& c) {
  if (c.ocp.horizon > embedded::kMaxHorizon) {
    return "horizon " + std::to_string(c.ocp.horizon) + " is above the firmware's " +
           std::to_string(embedded::kMaxHorizon);
  }
  if (std::isfinite(c.budget.max_wall_time_s) &&
      !std::holds_alternative<ProjectedNewtonOptions>(c.solver)) {
    return "on a target only projected_newton takes a deadline (budget.max_wall_time_s): cap "
           "budget.max_iterations instead";
  }
  return std::visit(
      [&](const auto& o) -> std::string {
        using Options = std::decay_t<decltype(o)>;
        constexpr bool kNewton = std::is_same_v<Options, ProjectedNewtonOptions>;
        if constexpr (kNewton || std::is_same_v<Options, CoordinateNewtonOptions>) {
          Options plain;
          if constexpr (kNewton) {
            plain.max_iterations = o.max_iterations;
          } else {
            plain.sweeps = o.sweeps;
          }
          if (c.target == ControllerTarget::kCortexM4F && o.precision != Precision::kSingle) {
            return "the cortex-m4f's firmware is built in single precision alone (its FPU has "
                   "no double): set precision: single";
          }
          plain.precision = o.precision;
          plain.initial_guess = o.initial_guess;
          if (to_json(SolverOptions(plain)) == to_json(c.solver)) return "";
          return "on a target " + std::string(solver_entry(c.solver).name) + " takes only " +
                 (kNewton ? "max_iterations" : "sweeps") + ", precision and initial_guess";
        } else {
          return "solver " + std::string(solver_entry(c.solver).name) +
                 " runs on the host only (a target runs projected_newton or coordinate_newton)";
        }
      },
      c.solver);
}

}  // namespace

Controller parse_controller(const YAML::Node& node, const std::string& path, Objective objective) {
  Controller c;
  c.path = path;
  YamlMap map(node, path);
  // A run's definition holds this file as written: the report reads its name and options.
  c.name = map.require_string(schema::definition::kName);
  const std::string solver = map.require_string("solver");
  const YAML::Node options = map.child_mapping(schema::resolved::kSolverOptions);
  OcpDefinition& d = c.ocp;
  d.parameters =
      parse_parameters(map.child("model_parameters"), map.child_path("model_parameters"));
  d.cost = parse_cost(map.child("cost"), map.child_path("cost"), objective);
  read_horizon_and_sampling_time(map, d);
  d.discretisation = map.get_enum("discretisation", kDiscretisationNames, d.discretisation);
  c.warm_start = map.get_bool("warm_start", c.warm_start);
  c.shift = map.get_enum("shift", kShiftNames, c.shift);
  c.budget = parse_budget(map.child("budget"), map.child_path("budget"));
  c.target = map.get_enum("target", kControllerTargetNames, c.target);
  map.finish();
  // Every option checked now, not at run time.
  c.solver = read_solver_options(solver, options, path, "solver");
  if (c.target != ControllerTarget::kHost) {
    const std::string why = why_not_on_target(c);
    if (!why.empty()) throw ConfigError(path + ".target", why);
  }
  return c;
}

}  // namespace hst
