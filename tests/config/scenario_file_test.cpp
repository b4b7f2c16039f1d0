// Scenario files: the paper's four load as the paper describes them (V.A),
// and bad input names its key; parameter uncertainty is reproducible.
#include "config/scenario_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_error.hpp"

namespace hst {
namespace {

using testing::HasSubstr;

std::string scenario_file(const std::string& name) {
  return std::string(HST_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml";
}

TEST(Scenario, ThePapersFourLoadWithTheirObjectiveAndSignals) {
  for (const char* name :
       {"velocity_constant", "velocity_harmonic", "torque_constant", "torque_harmonic"}) {
    const Scenario s = load_scenario_file(scenario_file(name));
    EXPECT_EQ(s.name, name);
    const bool velocity = s.name.rfind("velocity", 0) == 0;
    const bool harmonic = s.name.find("harmonic") != std::string::npos;
    EXPECT_EQ(s.objective, velocity ? Objective::kVelocity : Objective::kTorque) << name;
    EXPECT_EQ(s.duration_s, 60.0);
    EXPECT_EQ(s.disturbances.pump_speed_rad_s.amplitude > 0.0, harmonic) << name;
    EXPECT_EQ(s.disturbances.load_torque_Nm.amplitude > 0.0, harmonic) << name;
    EXPECT_NEAR(s.disturbances.pump_speed_rad_s.offset, 73.3, 0.01) << name;
    EXPECT_EQ(s.plant_parameters.name, "rostock_like");
  }
  // The velocity reference crosses the range-1 boundary and comes back.
  const Scenario v = load_scenario_file(scenario_file("velocity_constant"));
  EXPECT_EQ(v.reference.at(0.0), 30.0);
  EXPECT_EQ(v.reference.at(30.0), 130.0);
  EXPECT_EQ(v.reference.at(59.0), 30.0);
}

Scenario parse(const std::string& yaml) { return parse_scenario(YAML::Load(yaml), "s.yaml"); }

const char* kMinimal = "{name: x, reference: {initial: 30}, duration_s: 5";

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, BadInputNamesTheFileAndTheKey) {
  EXPECT_THAT(error_of(std::string(kMinimal) + ", settling_tim_s: 3}"),
              HasSubstr("did you mean 'settling_time_s'"));
  EXPECT_THAT(error_of("{name: x, duration_s: 5}"), HasSubstr("s.yaml: reference"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", settling_time_s: 9}"),
              HasSubstr("settling_time_s"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", plant: {integrator: {method: rk45}}}"),
              HasSubstr("plant.integrator.method"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", pump_speed_rad_s: {offset: 5, amplitude: 6}}"),
              HasSubstr("must stay positive"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", estimator: {process_std: [1, 2]}}"),
              HasSubstr("estimator.process_std"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", plant: {uncertainty: wobbly}}"),
              HasSubstr("unknown perturbation 'wobbly'"));
  EXPECT_THAT(error_of(std::string(kMinimal) +
                       ", plant: {uncertainty: {kind: random, spread: {C_X: 0.1}}}}"),
              HasSubstr("C_X: is not a model parameter"));
}

// The closed-loop cost's weights: the paper's for the objective unless set,
// each one alone; a negative weight and an input-rate weight are refused.
TEST(Scenario, JudgingWeightsDefaultToThePapersAndAreChecked) {
  const Scenario plain = parse(std::string(kMinimal) + ", objective: torque}");
  EXPECT_FALSE(plain.judging_weights.has_value());
  EXPECT_EQ(judging_cost(plain).weights.w1, paper_simulation_weights(Objective::kTorque).w1);
  const Scenario set =
      parse(std::string(kMinimal) + ", objective: torque, judging_weights: {w3: 0}}");
  ASSERT_TRUE(set.judging_weights.has_value());
  EXPECT_EQ(set.judging_weights->w3, 0.0);
  EXPECT_EQ(set.judging_weights->w1, paper_simulation_weights(Objective::kTorque).w1);
  EXPECT_THAT(error_of(std::string(kMinimal) + ", judging_weights: {w2: -1}}"),
              HasSubstr("judging_weights.w2"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", judging_weights: {w_du_M: 1}}"),
              HasSubstr("judging_weights"));
  EXPECT_THAT(error_of(std::string(kMinimal) + ", judging_weights: {w1: 0, w2: 0, w3: 0, w4: 0}}"),
              HasSubstr("at least one of w1..w4 positive"));
}

TEST(Scenario, ValuesThatCannotBeMeantAreRefused) {
  const std::pair<const char*, const char*> cases[] = {
      {"{name: x, reference: {initial: 1}, duration_s: 1e9}", "duration_s (line 1): must lie in"},
      {", plant: {disturbances: {leakage_per_pascal: -1e-12}}}", "leakage_per_pascal"},
      {", plant: {disturbances: {friction_torque_Nm: -1}}}", "friction_torque_Nm"},
      {", plant: {integrator: {relative_tolerance: 2}}}", "relative_tolerance"},
      {", plant: {uncertainty: {kind: random, seed: -1}}}", "seed (line 1): must lie in [0, "},
      {", plant: {uncertainty: ['']}}", "uncertainty (line 1): expected a mapping"},
      {", plant: {x0: {alpha_M: 5, alpha_P: 0, dp_Pa: 0, omega_M_rad_s: 0}}}",
       "plant.x0.alpha_M (line 1): must lie in [-0.5, 1.5], got 5"},
      {", estimator: {alpha: 3}}", "estimator.alpha"},
      {"{name: '', reference: {initial: 1}}", "name (line 1): must not be empty"},
      {", tracking_loss: {error_fraction: -0.1}}", "tracking_loss.error_fraction (line 1)"},
      {", tracking_loss: {window_s: 0}}", "tracking_loss.window_s (line 1): must lie in"},
      {", tracking_loss: {max_pressure_bar: .nan}}", "tracking_loss.max_pressure_bar"},
      {", tracking_loss: {window: 1}}", "did you mean 'window_s'"},
      {", tracking_loss: off}", "tracking_loss"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string file = text[0] == '{' ? std::string(text) : std::string(kMinimal) + text;
    EXPECT_THAT(error_of(file), HasSubstr(expected)) << text;
  }
}

TEST(Scenario, NamedPerturbationScalesThePlantNotTheModel) {
  const Scenario s = parse(std::string(kMinimal) + ", plant: {uncertainty: soft_heavy}}");
  const HstParameters nominal = rostock_like();
  EXPECT_DOUBLE_EQ(s.plant_parameters.C_H, 1.4 * nominal.C_H);
  EXPECT_DOUBLE_EQ(s.plant_parameters.J_V, 1.2 * nominal.J_V);
  EXPECT_DOUBLE_EQ(s.plant_parameters.V_P, nominal.V_P);
  EXPECT_EQ(s.plant_parameters.name, "rostock_like+soft_heavy");
}

TEST(Scenario, RandomPerturbationIsReproducibleAndWithinItsSpread) {
  const auto draw = [](int seed) {
    return parse(std::string(kMinimal) +
                 ", plant: {uncertainty: {kind: random, seed: " + std::to_string(seed) + "}}}")
        .plant_parameters;
  };
  const HstParameters a = draw(3), b = draw(3), c = draw(4), nominal = rostock_like();
  EXPECT_EQ(a.C_H, b.C_H);
  EXPECT_EQ(a.J_V, b.J_V);
  EXPECT_NE(a.C_H, c.C_H);
  // The suggested spread: C_H and d_V by 40 %, J_V and time constants by 20 %.
  EXPECT_LE(std::abs(a.C_H / nominal.C_H - 1.0), 0.4);
  EXPECT_LE(std::abs(a.J_V / nominal.J_V - 1.0), 0.2);
  EXPECT_NE(a.J_V, nominal.J_V);
  EXPECT_EQ(a.V_M, nominal.V_M);
}

TEST(Scenario, TheEstimatorFollowsTheControllersDiscretisationUnlessTold) {
  EXPECT_FALSE(parse(std::string(kMinimal) + "}").estimator_discretisation);
  EXPECT_EQ(
      parse(std::string(kMinimal) + ", estimator: {discretisation: rk4}}").estimator_discretisation,
      Discretisation::kRk4);
}

}  // namespace
}  // namespace hst
