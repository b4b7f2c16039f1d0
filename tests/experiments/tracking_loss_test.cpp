// The tracking-loss criterion on synthetic trajectories (an oscillation about
// the reference, a slow drift, a pressure excursion), and on a closed loop
// whose plant is stiffer and lighter than its model.
#include "experiments/tracking_loss.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "config/scenario_file.hpp"
#include "experiments/closed_loop.hpp"
#include "results/metrics.hpp"

namespace hst {
namespace {

using testing::HasSubstr;

constexpr double kTs = 0.05;

// 10 s at 50 ms: reference 100, output = reference + error(t).
template <typename Error>
std::vector<StepRecord> trajectory(Error error, double dp_Pa = 3e6) {
  std::vector<StepRecord> steps(200);
  for (int k = 0; k < 200; ++k) {
    StepRecord& r = steps[k];
    r.t = k * kTs;
    r.reference = 100.0;
    r.output = 100.0 + error(r.t);
    r.state = State<double>(1.0, 0.5, dp_Pa, r.output);
  }
  return steps;
}

TEST(TrackingLoss, AnOscillationThatCrossesZeroIsFoundByTheWindowsRms) {
  // |e| is below the threshold (10) a third of the time, so a test on |e|
  // held over the window would not fire; the window's RMS is 14.1 > 10.
  const auto steps = trajectory([](double t) { return t < 4.0 ? 0.1 : 20.0 * std::sin(7.0 * t); });
  const auto loss = find_tracking_loss(steps, 2.0, {}, "rad/s");
  ASSERT_TRUE(loss.has_value());
  EXPECT_GT(loss->time_s, 4.5);  // needs about half a window of the oscillation
  EXPECT_LT(loss->time_s, 5.0);
  EXPECT_THAT(loss->reason, HasSubstr("lost the reference at t = "));
  EXPECT_THAT(loss->reason,
              HasSubstr("rad/s, is above 0.1 of the reference's largest magnitude (100 rad/s)"));
}

TEST(TrackingLoss, AnErrorBelowTheThresholdOrBeforeSettlingIsNoLoss) {
  EXPECT_FALSE(find_tracking_loss(trajectory([](double) { return 9.9; }), 2.0, {}, "N m"));
  // Large until t = 3 s, the settling time: not counted.
  EXPECT_FALSE(find_tracking_loss(trajectory([](double t) { return t < 3.0 ? 50.0 : 1.0; }), 3.0,
                                  {}, "N m"));
  // Just above, and held for the whole window: a loss one window after settling.
  const auto loss = find_tracking_loss(trajectory([](double) { return 10.5; }), 2.0, {}, "N m");
  ASSERT_TRUE(loss.has_value());
  EXPECT_NEAR(loss->time_s, 2.0 + 1.0 - kTs, 1e-9);
}

TEST(TrackingLoss, TheFractionAndThePressureLimitAreTheScenarios) {
  const auto drift = [](double t) { return 2.0 * t; };  // 20 at the end
  const auto with = [](double error_fraction, double max_pressure_bar) {
    TrackingLossCriterion c;
    c.error_fraction = error_fraction;
    c.max_pressure_bar = max_pressure_bar;
    return c;
  };
  EXPECT_FALSE(find_tracking_loss(trajectory(drift), 2.0, with(0.0, 0.0), "rad/s"));
  EXPECT_FALSE(find_tracking_loss(trajectory(drift), 2.0, with(0.25, 0.0), "rad/s"));
  EXPECT_TRUE(find_tracking_loss(trajectory(drift), 2.0, with(0.15, 0.0), "rad/s"));

  EXPECT_FALSE(find_tracking_loss(trajectory(drift, -2.4e7), 2.0, with(0.0, 250.0), "rad/s"));
  const auto loss = find_tracking_loss(trajectory(drift, -2.6e7), 2.0, with(0.0, 250.0), "rad/s");
  ASSERT_TRUE(loss.has_value());
  EXPECT_EQ(loss->time_s, 0.0);  // at any time, settling or not
  EXPECT_THAT(loss->reason,
              HasSubstr("the pressure reached -260 bar at t = 0 s, beyond the limit of +-250 bar"));
}

// The plant's stiff_light perturbation (C_H, d_V x 0.6; J_V, T_uP, T_uM x 0.8)
// against the nominal model: the loop oscillates once the motor angle drops
// in range 2 (the pressure swings by hundreds of bar), and the run is not ok.
TEST(TrackingLoss, AStiffLightPlantMakesTheClosedLoopLoseTheReference) {
  Scenario scenario =
      load_scenario_file(std::string(HST_SOURCE_DIR) + "/configs/scenarios/velocity_constant.yaml");
  Scenario nominal = scenario;
  ParameterUncertainty stiff_light;
  stiff_light.kind = "stiff_light";
  scenario.plant_parameters = perturbed(scenario.plant_parameters, stiff_light);
  Controller controller;
  controller.name = "projected_newton";
  controller.solver = ProjectedNewtonOptions{};
  const auto solver = controller.make_solver();
  const ClosedLoopResult lost = run_closed_loop(scenario, controller, 1, *solver);
  EXPECT_EQ(lost.status, RunStatus::kLostReference);
  EXPECT_THAT(lost.message, HasSubstr("lost the reference at t = "));
  ASSERT_TRUE(lost.lost_reference_at_s.has_value());
  EXPECT_GT(*lost.lost_reference_at_s, 15.0);  // in range 2, not during the first ramp
  EXPECT_EQ(lost.steps.size(), 1200u);         // the run goes on to its end
  EXPECT_EQ(summarise(lost, scenario, controller).lost_reference_at_s, *lost.lost_reference_at_s);

  const ClosedLoopResult kept = run_closed_loop(nominal, controller, 1, *solver);
  EXPECT_EQ(kept.status, RunStatus::kOk) << kept.message;
  EXPECT_TRUE(std::isnan(summarise(kept, nominal, controller).lost_reference_at_s));
}

}  // namespace
}  // namespace hst
