#include "config/controller_file.hpp"

#include "config/instance_file.hpp"
#include "config/solver_options_file.hpp"
#include "config/yaml_map.hpp"
#include "results/schema.hpp"

namespace hst {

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
  map.finish();
  // Every option checked now, not at run time.
  c.solver = read_solver_options(solver, options, path, "solver");
  return c;
}

}  // namespace hst
