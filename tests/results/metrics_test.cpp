// The closed-loop cost of a short run computed by hand (docs/results.md,
// "The closed-loop cost").
#include "results/metrics.hpp"

#include <gtest/gtest.h>

namespace hst {
namespace {

// A step where the pressure rate of eq. 9 is 0: the pump at zero angle
// (tan 0 = 0), the motor still, no leakage.
StepRecord still_step(double t, double reference, double alpha_M, double dp_Pa) {
  StepRecord r{};
  r.t = t;
  r.reference = reference;
  r.pump_speed_rad_s = 73.3;
  r.state = State<double>(alpha_M, 0.0, dp_Pa, 0.0);
  return r;
}

Scenario velocity_scenario() {
  Scenario s;
  s.objective = Objective::kVelocity;
  s.settling_time_s = 0.05;
  return s;
}

TEST(ClosedLoopCost, AShortRunByHand) {
  // The paper's velocity weights: w1 8e4, w3 1e6, w4 1.1e5, p 0.6.
  // Step 1: e = 1, alpha_M = 1: 8e4 + 1.1e5 * 0.36 = 119600.
  // Step 2: e = 2, alpha_M = 0.5: 8e4 * 4 + 1e6 * 0.25 + 39600 = 609600.
  const std::vector<StepRecord> steps{still_step(0.0, 1.0, 1.0, 1e6),
                                      still_step(0.05, 2.0, 0.5, 2e6)};
  const ClosedLoopCost c = closed_loop_cost(steps, velocity_scenario());
  EXPECT_NEAR(c.terms[0], 400000.0, 1e-6);  // tracking
  EXPECT_NEAR(c.terms[1], 0.0, 1e-9);       // pressure rate
  EXPECT_NEAR(c.terms[2], 250000.0, 1e-6);  // motor away from full displacement
  EXPECT_NEAR(c.terms[3], 79200.0, 1e-6);   // pump away from p
  EXPECT_NEAR(c.total, 729200.0, 1e-6);
  // After settling (t >= 0.05): the second step alone.
  EXPECT_DOUBLE_EQ(c.mean_motor_displacement, 0.5);
  EXPECT_DOUBLE_EQ(c.mean_pressure_Pa, 2e6);
  EXPECT_DOUBLE_EQ(c.peak_pressure_Pa, 2e6);
  EXPECT_NEAR(c.rms_pressure_rate_Pa_s, 0.0, 1e-9);
}

TEST(ClosedLoopCost, AScenariosOwnWeightsJudgeAndTheInputRateTermsDoNot) {
  const std::vector<StepRecord> steps{still_step(0.0, 1.0, 1.0, 1e6),
                                      still_step(0.05, 2.0, 0.5, 2e6)};
  Scenario s = velocity_scenario();
  CostWeights w = paper_simulation_weights(Objective::kVelocity);
  w.w1 = 0.0;
  w.w_du_M = w.w_du_P = 1e8;  // no part of the closed-loop cost
  s.judging_weights = w;
  EXPECT_NEAR(closed_loop_cost(steps, s).total, 729200.0 - 400000.0, 1e-6);
}

TEST(ClosedLoopCost, ThePressureRateTermIsEq9InBarPerSecond) {
  // The motor turning at full displacement: dp' = -motor_flow sin(alpha_M_max) omega_M.
  StepRecord r = still_step(0.05, 0.0, 1.0, 1e6);
  r.state[kOmegaM] = 10.0;
  r.reference = 10.0;  // no tracking error
  const Scenario s = velocity_scenario();
  const ModelCoefficients m(s.plant_parameters);
  const double rate = -m.motor_flow * std::sin(s.plant_parameters.alpha_M_max) * 10.0;
  const ClosedLoopCost c = closed_loop_cost({r}, s);
  const double w2 = paper_simulation_weights(Objective::kVelocity).w2;
  EXPECT_NEAR(c.terms[1], w2 * (rate * 1e-5) * (rate * 1e-5), 1e-9 * c.terms[1]);
  EXPECT_NEAR(c.rms_pressure_rate_Pa_s, std::abs(rate), 1e-9 * std::abs(rate));
}

TEST(ClosedLoopCost, ThePressureRateIsAtTheTrueLeakage) {
  // Pump at zero and the motor still: eq. 9's dp' is the leakage's alone,
  // -q_U / C_H, with the plant's true q_U (not the estimate, not zero).
  StepRecord r = still_step(0.05, 0.0, 1.0, 1e6);
  r.true_leakage = 2e-6;
  const Scenario s = velocity_scenario();
  const double rate = -r.true_leakage / s.plant_parameters.C_H;
  const ClosedLoopCost c = closed_loop_cost({r}, s);
  const double w2 = paper_simulation_weights(Objective::kVelocity).w2;
  EXPECT_NEAR(c.terms[1], w2 * (rate * 1e-5) * (rate * 1e-5), 1e-9 * c.terms[1]);
  EXPECT_NEAR(c.rms_pressure_rate_Pa_s, std::abs(rate), 1e-9 * std::abs(rate));
}

}  // namespace
}  // namespace hst

namespace hst {
namespace {

// The worst case of a target run from hand-made step costs: the largest
// fixed part plus the cap times the longest iteration, each taken over
// every step, and its share of Ts at the stated clock.
TEST(TargetSteps, TheBoundFromHandMadeIterationCosts) {
  const auto step = [](double step, double solve, double longest, double fixed,
                       SolveStatus status) {
    StepRecord r{};
    r.step_instructions = step;
    r.solve_instructions = solve;
    r.longest_iteration_instructions = longest;
    r.fixed_instructions = fixed;
    r.solve_status = status;
    return r;
  };
  ClosedLoopResult run;
  run.steps = {step(100e3, 60e3, 20e3, 40e3, SolveStatus::kConverged),
               step(180e3, 80e3, 30e3, 100e3, SolveStatus::kConverged),        // largest fixed part
               step(150e3, 120e3, 45e3, 30e3, SolveStatus::kIterationLimit)};  // longest iteration
  run.target_clock_hz = 100e6;
  run.target_iteration_cap = 8;
  run.target_footprint = {.flash_bytes = 90e3,
                          .static_ram_bytes = 200,
                          .storage_bytes = 30e3,
                          .peak_stack_bytes = 12e3};
  run.target_cpi = {.fixed = 1.5, .iterations = 1.25};
  run.target_cpi_pessimistic = {.fixed = 2.0, .iterations = 2.5};
  run.target_mix_steps = 3;
  const record::TargetSteps t = summarise_target(run, 0.01);
  EXPECT_EQ(t.fixed_instructions_max, 100e3);
  EXPECT_EQ(t.longest_iteration_instructions, 45e3);
  EXPECT_EQ(t.bound_instructions, 100e3 + 8 * 45e3);
  // In cycles, each part at its own cycles an instruction; it fits by the pessimistic one.
  EXPECT_DOUBLE_EQ(t.bound_cycles, 100e3 * 1.5 + 8 * 45e3 * 1.25);
  EXPECT_DOUBLE_EQ(t.bound_cycles_pessimistic, 100e3 * 2.0 + 8 * 45e3 * 2.5);  // 1.1e6
  EXPECT_NEAR(t.bound_share_of_ts, 1.1e6 / 100e6 / 0.01, 1e-12);               // 1.1: does not fit
  EXPECT_EQ(t.mix_steps, 3);
  EXPECT_EQ(t.step_instructions_median, 150e3);
  EXPECT_EQ(t.step_instructions_max, 180e3);
  EXPECT_NEAR(t.solve_share_median, 0.6, 1e-12);  // 0.6, 0.444, 0.8
  EXPECT_EQ(t.capped_steps, 1);
  EXPECT_EQ(t.iteration_cap, 8);
  EXPECT_EQ(t.ram_bytes, 200 + 30e3 + 12e3);  // the RAM is its parts
  EXPECT_EQ(t.flash_bytes, 90e3);
}

TEST(TargetSteps, NoneOnTheHost) {
  ClosedLoopResult run;
  run.steps.resize(3);
  const record::TargetSteps t = summarise_target(run, 0.05);
  EXPECT_TRUE(std::isnan(t.bound_instructions));
  EXPECT_TRUE(std::isnan(t.bound_cycles_pessimistic));
  EXPECT_TRUE(std::isnan(t.ram_bytes));
}

}  // namespace
}  // namespace hst
