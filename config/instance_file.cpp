#include "config/instance_file.hpp"

#include <filesystem>

#include "config/yaml_map.hpp"
#include "core/units.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

HstParameters named_parameter_set(YamlMap& map, const std::string& key, const std::string& name) {
  if (name == "rostock_like") return rostock_like();
  map.fail(key, "unknown parameter set '" + shortened(name) + "'; available: rostock_like");
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

CostOptions parse_cost(YAML::Node node, const std::string& path, Objective objective) {
  CostOptions cost;
  cost.objective = objective;
  cost.weights = paper_simulation_weights(objective);
  YamlMap map(node, path);
  YamlMap weights(map.child("weights"), map.child_path("weights"));
  CostWeights& w = cost.weights;
  for (const auto& [key, value] :
       {std::pair{"w1", &w.w1}, std::pair{"w2", &w.w2}, std::pair{"w3", &w.w3},
        std::pair{"w4", &w.w4}, std::pair{"w_du_M", &w.w_du_M}, std::pair{"w_du_P", &w.w_du_P}}) {
    *value = weights.get_double(key, *value);
    if (*value < 0.0) weights.fail(key, "must not be negative");
  }
  w.p = weights.get_double("p", w.p);
  if (cost.weights.p < 0.0 || cost.weights.p > 1.0) weights.fail("p", "must lie in [0, 1]");
  weights.finish();
  cost.pressure_term = map.get_enum("pressure_term", kPressureTermNames, cost.pressure_term);
  cost.pressure_unit = map.get_enum("pressure_unit", kPressureUnitNames, cost.pressure_unit);
  map.finish();
  return cost;
}

void read_horizon_and_sampling_time(YamlMap& map, OcpDefinition& d) {
  d.horizon = map.get_int_in("horizon", d.horizon, 1, kMaxHorizon);
  d.sampling_time_s = map.get_double("sampling_time_s", d.sampling_time_s);
  if (d.sampling_time_s <= 0.0 || d.sampling_time_s > kMaxSamplingTime) {
    map.fail("sampling_time_s", "must lie in (0, " + std::to_string(kMaxSamplingTime) + "] s");
  }
}

State<double> parse_state(YamlMap& parent, const std::string& key) {
  if (!parent.has(key)) parent.fail(key, "is required (alpha_M, alpha_P, dp_Pa, omega_M_rad_s)");
  YamlMap x(parent.child(key), parent.child_path(key));
  for (const char* name : {"alpha_M", "alpha_P", "dp_Pa", "omega_M_rad_s"}) {
    if (!x.has(name)) x.fail(name, "is required (a number)");
  }
  // The displacements are fractions of their maxima. An estimate (the UKF's,
  // in a harvested instance) may lie a little outside [0, 1], so only values
  // more than half a displacement beyond it are refused; the pressure and
  // speed bounds are far past what the rig can reach (1000 bar, 9500 rpm).
  State<double> state;
  state << x.get_double_in("alpha_M", 0.0, -kDisplacementMargin, 1.0 + kDisplacementMargin),
      x.get_double_in("alpha_P", 0.0, -1.0 - kDisplacementMargin, 1.0 + kDisplacementMargin),
      x.get_double_in("dp_Pa", 0.0, -kMaxAbsPressurePa, kMaxAbsPressurePa),
      x.get_double_in("omega_M_rad_s", 0.0, -kMaxAbsSpeedRadS, kMaxAbsSpeedRadS);
  x.finish();
  return state;
}

HstParameters parse_parameters(const YAML::Node& node, const std::string& path) {
  if (node.IsDefined() && node.IsScalar()) {
    YAML::Node wrapped;
    wrapped[schema::definition::kParameterSet] = node;
    return parse_parameters(wrapped, path);
  }
  YamlMap map(node, path);
  const std::string set = map.get_string(schema::definition::kParameterSet, "rostock_like");
  HstParameters parameters = named_parameter_set(map, schema::definition::kParameterSet, set);
  bool overridden = false;
  for_each_parameter(parameters, [&](const char* key, double& value) {
    const double given = map.get_double(key, value);
    overridden = overridden || given != value;  // restating the set's value is no override
    value = given;
  });
  map.finish();
  if (overridden) parameters.name += "+overrides";
  validate(parameters, path);
  return parameters;
}

SolveBudget parse_budget(YAML::Node node, const std::string& path) {
  SolveBudget budget;
  YamlMap map(node, path);
  budget.max_wall_time_s = map.get_double("max_wall_time_s", budget.max_wall_time_s);
  if (budget.max_wall_time_s <= 0.0) map.fail("max_wall_time_s", "must be positive");
  budget.max_iterations = map.get_int("max_iterations", budget.max_iterations);
  if (budget.max_iterations < 1) map.fail("max_iterations", "must be at least 1");
  map.finish();
  return budget;
}

OcpInstance parse_instance(const YAML::Node& root) {
  OcpInstance instance;
  OcpDefinition& d = instance.definition;
  YamlMap map(root, "");

  d.parameters = parse_parameters(map.child("parameters"), "parameters");
  const Objective objective = map.get_enum("objective", kObjectiveNames, Objective::kVelocity);
  d.cost = parse_cost(map.child("cost"), "cost", objective);

  read_horizon_and_sampling_time(map, d);
  d.discretisation = map.get_enum("discretisation", kDiscretisationNames, d.discretisation);

  d.x0 = parse_state(map, "x0");
  if (map.has("previous_input")) {
    YamlMap u(map.child("previous_input"), "previous_input");
    d.previous_input << u.get_double_in("u_M", d.previous_input[0], d.parameters.eps_M, 1.0),
        u.get_double_in("u_P", d.previous_input[1], -1.0, 1.0);
    u.finish();
  }

  YamlMap disturbances(map.child("disturbances"), "disturbances");
  d.exogenous.q_U = disturbances.get_double("q_U_m3_s", 0.0);
  d.exogenous.tau_U = disturbances.get_double("tau_U_Nm", 0.0);
  disturbances.finish();

  if (map.has("pump_speed_rpm") && map.has("pump_speed_rad_s")) {
    map.fail("pump_speed_rad_s", "give the pump speed once: pump_speed_rpm or pump_speed_rad_s");
  }
  d.exogenous.omega_P = map.has("pump_speed_rad_s")
                            ? map.get_double("pump_speed_rad_s", 0.0)
                            : map.get_double("pump_speed_rpm", 700.0) * kRpmToRadPerSecond;
  if (d.exogenous.omega_P < 0.0 || d.exogenous.omega_P > kMaxAbsSpeedRadS) {
    map.fail(map.has("pump_speed_rad_s") ? "pump_speed_rad_s" : "pump_speed_rpm",
             "must lie in [0, " + std::to_string(static_cast<int>(kMaxAbsSpeedRadS)) + "] rad/s");
  }

  const std::vector<double> reference = map.require_doubles("reference");
  if (static_cast<int>(reference.size()) != d.horizon) {
    map.fail("reference",
             "has " + std::to_string(reference.size()) +
                 " values, expected one per horizon step (N = " + std::to_string(d.horizon) + ")");
  }
  d.reference = Eigen::Map<const Eigen::VectorXd>(reference.data(), d.horizon);

  if (map.has("initial_guess")) {
    const std::vector<double> guess = map.require_doubles("initial_guess");
    if (static_cast<int>(guess.size()) != 2 * d.horizon) {
      map.fail("initial_guess", "has " + std::to_string(guess.size()) + " values, expected 2N = " +
                                    std::to_string(2 * d.horizon) + " ([u_M,1..N, u_P,1..N])");
    }
    instance.initial_guess = Eigen::Map<const Eigen::VectorXd>(guess.data(), 2 * d.horizon);
  }

  YamlMap solver(map.child("solver"), "solver");
  instance.solver_name = solver.get_string("name", instance.solver_name);
  instance.solver_options = solver.child_mapping("options");
  solver.finish();

  instance.budget = parse_budget(map.child("budget"), "budget");

  map.finish();
  return instance;
}

YAML::Node read_yaml_file(const std::string& filename) {
  std::error_code error;
  const auto status = std::filesystem::status(filename, error);
  if (!std::filesystem::exists(status)) throw ConfigError(filename, "no such file");
  if (std::filesystem::is_directory(status)) throw ConfigError(filename, "is a folder, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(filename, "is not a regular file (a device, a pipe or a socket)");
  }
  try {
    return YAML::LoadFile(filename);
  } catch (const YAML::BadFile&) {
    throw ConfigError(filename, "cannot be read");
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        filename, "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

OcpInstance load_instance_file(const std::string& filename) {
  const YAML::Node root = read_yaml_file(filename);
  try {
    return parse_instance(root);
  } catch (const ConfigError& e) {
    throw ConfigError(filename, e.what());
  }
}

nlohmann::ordered_json describe(const OcpDefinition& d) {
  nlohmann::ordered_json parameters = {{"set", d.parameters.name}};
  for_each_parameter(d.parameters, [&](const char* key, double value) { parameters[key] = value; });
  const CostWeights& w = d.cost.weights;
  return {
      {"parameters", parameters},
      {"objective", to_string(d.cost.objective)},
      {"cost",
       {{"weights",
         {{"w1", w.w1},
          {"w2", w.w2},
          {"w3", w.w3},
          {"w4", w.w4},
          {"p", w.p},
          {"w_du_M", w.w_du_M},
          {"w_du_P", w.w_du_P}}},
        {"pressure_term", to_string(d.cost.pressure_term)},
        {"pressure_unit", to_string(d.cost.pressure_unit)}}},
      {"horizon", d.horizon},
      {"sampling_time_s", d.sampling_time_s},
      {"discretisation", to_string(d.discretisation)},
      {"pump_speed_rad_s", d.exogenous.omega_P},
      {"disturbances", {{"q_U_m3_s", d.exogenous.q_U}, {"tau_U_Nm", d.exogenous.tau_U}}},
      {"x0",
       {{"alpha_M", d.x0[kAlphaM]},
        {"alpha_P", d.x0[kAlphaP]},
        {"dp_Pa", d.x0[kPressure]},
        {"omega_M_rad_s", d.x0[kOmegaM]}}},
      {"previous_input", {{"u_M", d.previous_input[0]}, {"u_P", d.previous_input[1]}}},
      {"reference", to_vector(d.reference)},
  };
}

nlohmann::ordered_json to_instance_json(const OcpDefinition& definition,
                                        const std::optional<Eigen::VectorXd>& initial_guess) {
  nlohmann::ordered_json instance = describe(definition);
  instance["parameters"]["set"] = "rostock_like";  // the base every set derives from
  if (initial_guess) instance["initial_guess"] = to_vector(*initial_guess);
  return instance;
}

}  // namespace hst
