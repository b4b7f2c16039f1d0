#include "config/scenario_file.hpp"

#include <cmath>

#include "config/instance_file.hpp"
#include "config/yaml_map.hpp"
#include "core/units.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

// The longest scenario a file may ask for: an hour is 72000 steps at 50 ms.
constexpr double kMaxDurationS = 3600.0;

// A constant (a number) or {offset, amplitude, frequency_hz}.
Harmonic parse_harmonic(YamlMap& parent, const std::string& key, Harmonic fallback,
                        double scale = 1.0) {
  if (!parent.has(key)) return fallback;
  const YAML::Node node = parent.child(key);
  const std::string path = parent.child_path(key);
  if (node.IsScalar()) return {yaml_to_double(node, path) * scale, 0.0, 0.0};
  YamlMap map(node, path);
  Harmonic h;
  h.offset = map.require_double("offset") * scale;
  h.amplitude = map.get_double("amplitude", 0.0) * scale;
  h.frequency_hz = map.get_double("frequency_hz", 0.0);
  if (h.frequency_hz < 0.0) map.fail("frequency_hz", "must not be negative");
  map.finish();
  return h;
}

Reference parse_reference(YamlMap& parent) {
  if (!parent.has("reference")) parent.fail("reference", "is required (initial, segments)");
  YamlMap map(parent.child("reference"), "reference");
  const double initial = map.require_double("initial");
  std::vector<Reference::Segment> segments;
  const YAML::Node list = map.child("segments");
  if (!list.IsNull() && !list.IsSequence()) {
    map.fail("segments", "expected a list of {duration_s, to}");
  }
  for (std::size_t i = 0; list.IsSequence() && i < list.size(); ++i) {
    YamlMap segment(list[i], "reference.segments[" + std::to_string(i) + "]");
    const double duration = segment.require_double("duration_s");
    if (duration < 0.0) segment.fail("duration_s", "must not be negative");
    segments.push_back({duration, segment.require_double("to")});
    segment.finish();
  }
  map.finish();
  return Reference(initial, std::move(segments));
}

ParameterUncertainty parse_uncertainty(YamlMap& plant) {
  ParameterUncertainty u;
  if (!plant.has("uncertainty")) return u;
  const YAML::Node node = plant.child("uncertainty");
  const std::string path = plant.child_path("uncertainty");
  if (node.IsScalar()) {
    u.kind = yaml_to_name(node, path);
  } else {
    YamlMap map(node, path);
    u.kind = map.get_string("kind", "random");
    u.seed = static_cast<unsigned>(map.get_int_in("seed", 1, 0, kMaxSeed));
    if (map.has("spread")) {
      YamlMap spread(map.child("spread"), map.child_path("spread"));
      for (const auto& entry : map.child("spread")) {
        const std::string key = entry.first.Scalar();
        u.spread[key] = spread.get_double(key, 0.0);
      }
      spread.finish();
    } else {
      u.spread = suggested_spread();
    }
    map.finish();
  }
  if (u.kind == "random" && u.spread.empty()) u.spread = suggested_spread();
  return u;
}

ExtendedState<double> parse_std(YamlMap& map, const std::string& key,
                                const ExtendedState<double>& fallback) {
  if (!map.has(key)) return fallback;
  const std::vector<double> values = map.require_doubles(key);
  if (values.size() != 6) {
    map.fail(key, "expected 6 values (alpha_M, alpha_P, dp_Pa, omega_M, q_U, tau_U)");
  }
  for (double v : values) {
    if (!(v > 0.0)) map.fail(key, "every standard deviation must be positive");
  }
  return Eigen::Map<const ExtendedState<double>>(values.data());
}

void parse_plant(YamlMap& parent, Scenario& s) {
  YamlMap plant(parent.child("plant"), "plant");
  s.plant_parameters = parse_parameters(plant.child("parameters"), "plant.parameters");
  s.uncertainty = parse_uncertainty(plant);
  try {
    s.plant_parameters = perturbed(s.plant_parameters, s.uncertainty);
  } catch (const ConfigError& e) {
    throw ConfigError("plant", e.what());
  }
  PlantDisturbances& d = s.disturbances;
  YamlMap disturbances(plant.child("disturbances"), "plant.disturbances");
  d.leakage_per_pascal = disturbances.get_double("leakage_per_pascal", d.leakage_per_pascal);
  d.inertial_fraction = disturbances.get_double("inertial_fraction", d.inertial_fraction);
  d.friction_torque_Nm = disturbances.get_double("friction_torque_Nm", d.friction_torque_Nm);
  d.friction_speed_rad_s = disturbances.get_double("friction_speed_rad_s", d.friction_speed_rad_s);
  if (d.friction_speed_rad_s <= 0.0) disturbances.fail("friction_speed_rad_s", "must be positive");
  if (d.leakage_per_pascal < 0.0) disturbances.fail("leakage_per_pascal", "must not be negative");
  if (d.friction_torque_Nm < 0.0) disturbances.fail("friction_torque_Nm", "must not be negative");
  if (d.inertial_fraction <= -1.0) disturbances.fail("inertial_fraction", "must exceed -1");
  disturbances.finish();

  CvodeOptions& c = s.integrator;
  YamlMap integrator(plant.child("integrator"), "plant.integrator");
  c.method = integrator.get_enum("method", kCvodeMethodNames, c.method);
  c.relative_tolerance = integrator.get_double("relative_tolerance", c.relative_tolerance);
  if (c.relative_tolerance <= 0.0 || c.relative_tolerance >= 1.0) {
    integrator.fail("relative_tolerance", "must lie in (0, 1)");
  }
  if (integrator.has("absolute_tolerance")) {
    const std::vector<double> atol = integrator.require_doubles("absolute_tolerance");
    if (atol.size() != 4) integrator.fail("absolute_tolerance", "expected 4 values, one per state");
    c.absolute_tolerance = Eigen::Map<const State<double>>(atol.data());
    if ((c.absolute_tolerance.array() <= 0.0).any()) {
      integrator.fail("absolute_tolerance", "must be positive");
    }
  }
  c.max_steps = integrator.get_int("max_steps", static_cast<int>(c.max_steps));
  if (c.max_steps < 1) integrator.fail("max_steps", "must be at least 1");
  integrator.finish();

  if (plant.has("x0")) s.plant_x0 = parse_state(plant, "x0");
  plant.finish();
}

void parse_estimator(YamlMap& parent, Scenario& s) {
  UkfOptions& u = s.estimator;
  // A noise-free sensor still needs a positive R for the filter.
  u.sigma_dp_Pa = s.sigma_dp_Pa > 0.0 ? s.sigma_dp_Pa : 1e3;
  u.sigma_omega_rad_s = s.sigma_omega_rad_s > 0.0 ? s.sigma_omega_rad_s : 1e-3;
  YamlMap map(parent.child("estimator"), "estimator");
  u.alpha = map.get_double("alpha", u.alpha);
  if (u.alpha <= 0.0 || u.alpha > 1.0) map.fail("alpha", "must lie in (0, 1]");
  u.beta = map.get_double("beta", u.beta);
  if (u.beta < 0.0) map.fail("beta", "must not be negative");
  u.kappa = map.get_double("kappa", u.kappa);
  if (u.kappa <= -6.0) map.fail("kappa", "must exceed -n = -6");
  const std::string discretisation = map.get_string("discretisation", "controller");
  if (discretisation != "controller") {
    s.estimator_discretisation = enum_from_name(kDiscretisationNames, discretisation);
    if (!s.estimator_discretisation) {
      map.fail("discretisation", "expected controller, " + enum_choices(kDiscretisationNames) +
                                     ", got '" + shortened(discretisation) + "'");
    }
  }
  u.process_std = parse_std(map, "process_std", u.process_std);
  u.initial_std = parse_std(map, "initial_std", u.initial_std);
  u.sigma_dp_Pa = map.get_double("sigma_dp_Pa", u.sigma_dp_Pa);
  u.sigma_omega_rad_s = map.get_double("sigma_omega_rad_s", u.sigma_omega_rad_s);
  if (u.sigma_dp_Pa <= 0.0) map.fail("sigma_dp_Pa", "must be positive");
  if (u.sigma_omega_rad_s <= 0.0) map.fail("sigma_omega_rad_s", "must be positive");
  s.estimate_x0.head<4>() = map.has("x0") ? parse_state(map, "x0") : s.plant_x0;
  YamlMap initial(map.child("initial_disturbances"), map.child_path("initial_disturbances"));
  s.estimate_x0[kLeakage] = initial.get_double("q_U_m3_s", 0.0);
  s.estimate_x0[kTorqueDisturbance] = initial.get_double("tau_U_Nm", 0.0);
  initial.finish();
  map.finish();
}

// When a run has lost the reference (experiments/tracking_loss.hpp).
void parse_tracking_loss(YamlMap& map, Scenario& s) {
  YamlMap loss(map.child("tracking_loss"), "tracking_loss");
  TrackingLossCriterion& c = s.tracking_loss;
  c.error_fraction = loss.get_double("error_fraction", c.error_fraction);
  c.window_s = loss.get_double("window_s", c.window_s);
  c.max_pressure_bar = loss.get_double("max_pressure_bar", c.max_pressure_bar);
  if (!(c.error_fraction >= 0.0 && std::isfinite(c.error_fraction))) {
    loss.fail("error_fraction", "must be a finite number, at least 0 (0: not checked)");
  }
  if (!(c.window_s > 0.0 && c.window_s <= kMaxDurationS)) {
    loss.fail("window_s", "must lie in (0, " + std::to_string(int(kMaxDurationS)) + "] s");
  }
  if (!(c.max_pressure_bar >= 0.0 && std::isfinite(c.max_pressure_bar))) {
    loss.fail("max_pressure_bar", "must be a finite number, at least 0 (0: not checked)");
  }
  loss.finish();
}

// The closed-loop cost's weights w1..w4, p (eq. 10 / 29-30), each defaulting
// to the paper's for the objective; a formulation's w_du is no part of it.
void parse_judging_weights(YamlMap& map, Scenario& s) {
  if (!map.has("judging_weights")) return;
  YamlMap weights(map.child("judging_weights"), map.child_path("judging_weights"));
  CostWeights w = paper_simulation_weights(s.objective);
  for (const auto& [key, value] : {std::pair{"w1", &w.w1}, std::pair{"w2", &w.w2},
                                   std::pair{"w3", &w.w3}, std::pair{"w4", &w.w4}}) {
    *value = weights.get_double(key, *value);
    if (!(*value >= 0.0) || !std::isfinite(*value))
      weights.fail(key, "must be finite, not negative");
  }
  w.p = weights.get_double("p", w.p);
  if (!(w.p >= 0.0 && w.p <= 1.0)) weights.fail("p", "must lie in [0, 1]");
  weights.finish();
  if (w.w1 == 0.0 && w.w2 == 0.0 && w.w3 == 0.0 && w.w4 == 0.0) {
    map.fail("judging_weights", "needs at least one of w1..w4 positive: a cost of 0 ranks nothing");
  }
  s.judging_weights = w;
}

}  // namespace

Scenario parse_scenario(const YAML::Node& node, const std::string& path) {
  try {
    Scenario s;
    YamlMap map(node, "");
    map.expect_keys({schema::definition::kName, "description", "objective", "reference",
                     "duration_s", "settling_time_s", "pump_speed_rpm", "pump_speed_rad_s",
                     "load_torque_Nm", "tracking_loss", "plant", "sensor", "estimator",
                     "judging_weights"});
    s.name = map.require_string(schema::definition::kName);  // the report reads it
    map.get_string("description", "");
    s.objective = map.get_enum("objective", kObjectiveNames, s.objective);
    parse_judging_weights(map, s);
    s.reference = parse_reference(map);
    s.duration_s = map.get_double("duration_s", s.reference.duration_s());
    if (s.duration_s <= 0.0 || s.duration_s > kMaxDurationS) {
      map.fail("duration_s", "must lie in (0, " + std::to_string(int(kMaxDurationS)) + "] s");
    }
    s.settling_time_s = map.get_double("settling_time_s", s.settling_time_s);
    if (s.settling_time_s < 0.0 || s.settling_time_s >= s.duration_s) {
      map.fail("settling_time_s", "must lie in [0, duration_s)");
    }
    parse_tracking_loss(map, s);
    if (map.has("pump_speed_rpm") && map.has("pump_speed_rad_s")) {
      map.fail("pump_speed_rad_s", "give the pump speed once: pump_speed_rpm or pump_speed_rad_s");
    }
    PlantDisturbances& d = s.disturbances;
    d.pump_speed_rad_s = map.has("pump_speed_rpm")
                             ? parse_harmonic(map, "pump_speed_rpm", {}, kRpmToRadPerSecond)
                             : parse_harmonic(map, "pump_speed_rad_s", d.pump_speed_rad_s);
    if (d.pump_speed_rad_s.offset - std::abs(d.pump_speed_rad_s.amplitude) <= 0.0) {
      map.fail(map.has("pump_speed_rpm") ? "pump_speed_rpm" : "pump_speed_rad_s",
               "the pump speed must stay positive");
    }
    d.load_torque_Nm = parse_harmonic(map, "load_torque_Nm", d.load_torque_Nm);
    parse_plant(map, s);

    YamlMap sensor(map.child("sensor"), "sensor");
    s.sigma_dp_Pa = sensor.get_double("sigma_dp_Pa", s.sigma_dp_Pa);
    s.sigma_omega_rad_s = sensor.get_double("sigma_omega_rad_s", s.sigma_omega_rad_s);
    if (s.sigma_dp_Pa < 0.0) sensor.fail("sigma_dp_Pa", "must not be negative");
    if (s.sigma_omega_rad_s < 0.0) sensor.fail("sigma_omega_rad_s", "must not be negative");
    sensor.finish();
    parse_estimator(map, s);
    map.finish();
    return s;
  } catch (const ConfigError& e) {
    if (path.empty()) throw;
    throw ConfigError(path, e.what());
  }
}

Scenario load_scenario_file(const std::string& filename) {
  return parse_scenario(read_yaml_file(filename), filename);
}

}  // namespace hst
