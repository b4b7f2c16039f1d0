// The paper's Table I on a short run: the velocity scenario (first 15 s,
// the ramp across the range-1 boundary) with the prediction model
// discretised by Euler, Euler-Heun and RK4, solved exactly (projected_newton)
// so that the solver's own error does not hide the discretisation's. The
// sensor is noise-free here: with the paper's noise the Heun and RK4 errors
// lie within the noise's spread (see docs/findings.md, Table I). With
// Euler the loop oscillates from the first seconds, and the run is marked as
// having lost the reference (experiments/tracking_loss.hpp).
#include <gtest/gtest.h>

#include "config/scenario_file.hpp"
#include "results/metrics.hpp"

namespace hst {
namespace {

double rms_error(Discretisation discretisation, RunStatus expected = RunStatus::kOk) {
  Scenario scenario =
      load_scenario_file(std::string(HST_SOURCE_DIR) + "/configs/scenarios/velocity_constant.yaml");
  scenario.duration_s = 15.0;
  scenario.sigma_dp_Pa = scenario.sigma_omega_rad_s = 0.0;
  scenario.estimator.sigma_dp_Pa = 1e3;
  scenario.estimator.sigma_omega_rad_s = 1e-3;
  Controller controller;
  controller.name = "projected_newton";
  controller.solver = ProjectedNewtonOptions{};
  controller.ocp.discretisation = discretisation;
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  EXPECT_EQ(result.status, expected) << result.message;
  return summarise(result, scenario, controller).rms_error;
}

TEST(TableOne, EulerIsWorstRk4BestAndHeunCloseToRk4) {
  const double euler = rms_error(Discretisation::kEuler, RunStatus::kLostReference);
  const double heun = rms_error(Discretisation::kHeun);
  const double rk4 = rms_error(Discretisation::kRk4);
  std::cout << "RMS tracking error (rad/s): Euler " << euler << ", Euler-Heun " << heun << ", RK4 "
            << rk4 << "\n";
  EXPECT_GT(euler, heun);
  EXPECT_GT(heun, rk4);
  // "Close": Heun's gap to RK4 is a small part of Euler's.
  EXPECT_LT(heun - rk4, 0.1 * (euler - rk4));
}

}  // namespace
}  // namespace hst
