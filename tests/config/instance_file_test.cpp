// The OCP instance format: a valid file, and every kind of bad input giving
// a ConfigError that names the file and the key.
#include "config/instance_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/temp_file.hpp"

namespace hst {
namespace {

using testing_support::kValidInstance;
using testing_support::TempDir;

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test bug: '" + from + "' not in text");
  return text.replace(at, from.size(), to);
}

std::string load_error(const std::string& text) {
  const TempDir dir;
  const std::string file = dir.write("instance.yaml", text);
  try {
    load_instance_file(file);
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file, 0), 0u) << "message must start with the file name: " << message;
    return message;
  }
  return "";
}

TEST(InstanceFile, ReadsEveryField) {
  const TempDir dir;
  const OcpInstance instance = load_instance_file(dir.write(
      "i.yaml", std::string(kValidInstance) +
                    "cost: {weights: {w1: 2.3e4, w_du_P: 7e4}, pressure_term: level, "
                    "pressure_unit: Pa}\n"
                    "previous_input: {u_M: 0.8, u_P: -0.25}\n"
                    "initial_guess: [1, 1, 1, 0.5, 0.5, 0.5]\n"
                    "solver: {name: coordinate_newton, options: {sweeps: 4}}\n"
                    "budget: {max_wall_time_s: 0.01, max_iterations: 3}\n"));
  const OcpDefinition& d = instance.definition;
  EXPECT_EQ(d.parameters.name, "rostock_like");
  EXPECT_EQ(d.horizon, 3);
  EXPECT_EQ(d.discretisation, Discretisation::kHeun);
  EXPECT_NEAR(d.exogenous.omega_P, 73.30382858, 1e-8);
  EXPECT_EQ(d.exogenous.tau_U, 7.0);
  EXPECT_EQ(d.x0[kPressure], 1.5e6);
  EXPECT_EQ(d.reference, Eigen::Vector3d(41, 42, 43));
  EXPECT_EQ(d.cost.weights.w1, 2.3e4);
  EXPECT_EQ(d.cost.weights.w3, 1e6);  // the paper's, not overridden
  EXPECT_EQ(d.cost.weights.w_du_M, 0.0);  // off unless given
  EXPECT_EQ(d.cost.weights.w_du_P, 7e4);
  EXPECT_EQ(d.previous_input, Input<double>(0.8, -0.25));
  EXPECT_EQ(d.cost.pressure_term, PressureTerm::kLevel);
  EXPECT_EQ(d.cost.pressure_unit, PressureUnit::kPa);
  ASSERT_TRUE(instance.initial_guess.has_value());
  EXPECT_EQ(instance.initial_guess->size(), 6);
  EXPECT_EQ(instance.solver_options["sweeps"].as<int>(), 4);
  EXPECT_EQ(instance.budget.max_iterations, 3);
}

TEST(InstanceFile, TorqueObjectiveTakesThePaperTorqueWeights) {
  const TempDir dir;
  const OcpInstance instance =
      load_instance_file(dir.write("i.yaml", replace(kValidInstance, "velocity", "torque")));
  EXPECT_EQ(instance.definition.cost.weights.w1, 4.5e7);
}

TEST(InstanceFile, ParameterOverridesAreMarkedAndValidated) {
  const TempDir dir;
  const OcpInstance instance = load_instance_file(
      dir.write("i.yaml", replace(kValidInstance, "parameters: rostock_like",
                                  "parameters: {set: rostock_like, C_H: 2.0e-12}")));
  EXPECT_EQ(instance.definition.parameters.C_H, 2.0e-12);
  EXPECT_EQ(instance.definition.parameters.name, "rostock_like+overrides");
}

// A harvested instance starts from the UKF's estimate, which may lie a little
// outside the physical box (1.00025 was seen in the default campaign).
TEST(InstanceFile, EstimatedStatesSlightlyOutsideTheBoxAreAccepted) {
  const TempDir dir;
  const OcpInstance instance = load_instance_file(
      dir.write("i.yaml", replace(replace(kValidInstance, "alpha_M: 1.0", "alpha_M: 1.00025"),
                                  "alpha_P: 0.5", "alpha_P: -1.0007")));
  EXPECT_EQ(instance.definition.x0[kAlphaM], 1.00025);
  EXPECT_EQ(instance.definition.x0[kAlphaP], -1.0007);
}

struct BadInput {
  const char* name;
  std::string text;
  const char* expected;  // a regular expression the message must contain
};

void PrintTo(const BadInput& value, std::ostream* out) { *out << value.name; }

class InstanceFileRejects : public testing::TestWithParam<BadInput> {};

TEST_P(InstanceFileRejects, WithAMessageNamingTheKey) {
  const std::string message = load_error(GetParam().text);
  EXPECT_THAT(message, testing::ContainsRegex(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, InstanceFileRejects,
    testing::Values(
        BadInput{"SyntaxError", std::string(kValidInstance) + "reference: [1, 2\n",
                 "YAML syntax error at line"},
        BadInput{"NotAMapping", "- 1\n- 2\n", "expected a mapping"},
        BadInput{"UnknownKey", std::string(kValidInstance) + "horizn: 3\n",
                 "horizn \\(line 10\\): unknown key 'horizn' \\(did you mean 'horizon'\\?\\)"},
        BadInput{"DuplicateKey", std::string(kValidInstance) + "horizon: 4\n",
                 "horizon \\(line 10\\): duplicate key"},
        BadInput{"WrongType", replace(kValidInstance, "horizon: 3", "horizon: three"),
                 "horizon \\(line 3\\): expected an integer, got 'three'"},
        BadInput{"HorizonBelowOne", replace(kValidInstance, "horizon: 3", "horizon: 0"),
                 "horizon.*must lie in \\[1, 200\\], got 0"},
        // Values that cannot be meant: each range is in docs/instance-format.md.
        BadInput{"HorizonOfAMillion", replace(kValidInstance, "horizon: 3", "horizon: 1000000"),
                 "horizon \\(line 3\\): must lie in \\[1, 200\\], got 1000000"},
        BadInput{"HorizonBeyondInt", replace(kValidInstance, "horizon: 3", "horizon: 99999999999"),
                 "horizon \\(line 3\\): expected an integer, got '99999999999'"},
        BadInput{"SamplingTimeOfAMinute",
                 replace(kValidInstance, "sampling_time_s: 0.05", "sampling_time_s: 60"),
                 "sampling_time_s \\(line 4\\): must lie in \\(0, 1"},
        BadInput{"MotorDisplacementAboveOne", replace(kValidInstance, "alpha_M: 1.0", "alpha_M: 5"),
                 "x0.alpha_M \\(line 7\\): must lie in \\[-0.5, 1.5\\], got 5"},
        BadInput{"PumpDisplacementBelowMinusOne",
                 replace(kValidInstance, "alpha_P: 0.5", "alpha_P: -2"),
                 "x0.alpha_P.*must lie in \\[-1.5, 1.5\\], got -2"},
        BadInput{"PressureOfAMillionBar", replace(kValidInstance, "dp_Pa: 1.5e6", "dp_Pa: 1e11"),
                 "x0.dp_Pa.*must lie in \\[-1e\\+08, 1e\\+08\\]"},
        BadInput{"NegativePumpSpeed",
                 replace(kValidInstance, "pump_speed_rpm: 700", "pump_speed_rpm: -700"),
                 "pump_speed_rpm.*must lie in \\[0, 1000\\] rad/s"},
        BadInput{"EmptySolverName", std::string(kValidInstance) + "solver: {name: ''}\n",
                 "solver.name \\(line 10\\): must not be empty"},
        BadInput{"ListAsKey", std::string(kValidInstance) + "[a, b]: 1\n",
                 "top level \\(line 10\\): expected a name as key, got a list"},
        BadInput{"HugeUnknownKey", std::string(kValidInstance) + std::string(1000, 'k') + ": 1\n",
                 "unknown key 'k{60}\\.\\.\\. \\(1000 characters\\)'"},
        BadInput{"ReferenceTooShort", replace(kValidInstance, "[41, 42, 43]", "[41, 42]"),
                 "reference.*has 2 values, expected one per horizon step \\(N = 3\\)"},
        BadInput{"NaNInReference", replace(kValidInstance, "[41, 42, 43]", "[41, .nan, 43]"),
                 "reference\\[1\\].*must be finite"},
        BadInput{"NaNInState", replace(kValidInstance, "dp_Pa: 1.5e6", "dp_Pa: .nan"),
                 "x0.dp_Pa.*must be finite"},
        BadInput{"InfinitePumpSpeed",
                 replace(kValidInstance, "pump_speed_rpm: 700", "pump_speed_rpm: .inf"),
                 "pump_speed_rpm.*must be finite"},
        BadInput{"MissingState", replace(kValidInstance, "dp_Pa: 1.5e6, ", ""),
                 "x0.dp_Pa.*is required"},
        BadInput{"UnknownObjective",
                 replace(kValidInstance, "objective: velocity", "objective: speed"),
                 "objective.*expected velocity or torque, got 'speed'"},
        BadInput{"UnknownDiscretisation",
                 replace(kValidInstance, "discretisation: heun", "discretisation: rk45"),
                 "discretisation.*expected euler, heun or rk4"},
        BadInput{"UnknownParameterSet", replace(kValidInstance, "rostock_like", "bochum"),
                 "parameters.set.*unknown parameter set 'bochum'"},
        BadInput{"UnknownParameter",
                 replace(kValidInstance, "parameters: rostock_like", "parameters: {C_h: 1e-12}"),
                 "parameters.C_h.*unknown key 'C_h' \\(did you mean 'C_H'\\?\\)"},
        BadInput{"NegativeParameter",
                 replace(kValidInstance, "parameters: rostock_like", "parameters: {J_V: -0.2}"),
                 "parameters.J_V: must be positive"},
        BadInput{"EpsMOutOfRange",
                 replace(kValidInstance, "parameters: rostock_like", "parameters: {eps_M: 1.5}"),
                 "parameters.eps_M: must lie in \\(0, 1\\)"},
        BadInput{"NegativeWeight", std::string(kValidInstance) + "cost: {weights: {w3: -1}}\n",
                 "cost.weights.w3.*must not be negative"},
        BadInput{"NegativeInputRateWeight",
                 std::string(kValidInstance) + "cost: {weights: {w_du_M: -1}}\n",
                 "cost.weights.w_du_M.*must not be negative"},
        BadInput{"PreviousInputOutsideItsBounds",
                 std::string(kValidInstance) + "previous_input: {u_M: 0.1}\n",
                 "previous_input.u_M.*must lie in"},
        BadInput{"InitialGuessWrongLength", std::string(kValidInstance) + "initial_guess: [1, 1]\n",
                 "initial_guess.*expected 2N = 6"},
        BadInput{"BothPumpSpeeds", std::string(kValidInstance) + "pump_speed_rad_s: 73\n",
                 "give the pump speed once"},
        BadInput{"BadBudget", std::string(kValidInstance) + "budget: {max_iterations: 0}\n",
                 "budget.max_iterations.*at least 1"},
        // A scalar or a list where a mapping belongs, found at load (it was ignored).
        BadInput{"ScalarSolverOptions",
                 std::string(kValidInstance) + "solver: {name: coordinate_newton, options: 5}\n",
                 "solver.options \\(line 10\\): expected a mapping of key: value, got '5'"},
        BadInput{"ListSolverOptions",
                 std::string(kValidInstance) + "solver: {name: ipopt, options: [1, 2]}\n",
                 "solver.options \\(line 10\\): expected a mapping of key: value, got a list"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(InstanceFile, MissingFileIsNamed) {
  try {
    load_instance_file("/nonexistent/instance.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/instance.yaml: no such file");
  }
}

}  // namespace
}  // namespace hst
