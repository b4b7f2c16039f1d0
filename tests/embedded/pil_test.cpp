// Processor in the loop on both targets, a few dozen steps each: the run on
// the target follows the host's run of the same controller and seed. In
// double on the M7 to the last digits that newlib's and glibc's libm
// allow; in single precision on the M4F to float's rounding. Every step
// after the first allocates nothing (the run throws otherwise), and its
// instruction counts are the whole step's and the solve's. Needs the
// controller firmware of both target presets: scripts/embedded.sh builds
// them and runs this with HST_FIRMWARE_ROOT set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "../temp_file.hpp"
#include "config/solver_options_file.hpp"
#include "embedded/host/pil_run.hpp"

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;

Scenario short_velocity_step() {
  Scenario s;
  s.name = "short";
  s.objective = Objective::kVelocity;
  s.reference = Reference(30.0, {{0.5, 30.0}, {1.0, 50.0}});
  s.duration_s = 2.0;  // 40 steps
  s.settling_time_s = 0.5;
  s.plant_x0 = State<double>(1.0, 0.4, 1.4e6, 29.0);
  s.estimate_x0 << 1.0, 0.4, 1.4e6, 29.0, 1.4e-6, 7.0;
  return s;
}

Controller controller(const char* solver, const char* options, ControllerTarget target) {
  Controller c;
  c.name = solver;
  c.solver = read_solver_options(solver, YAML::Load(options));
  c.ocp.cost.objective = Objective::kVelocity;
  c.ocp.cost.weights = paper_simulation_weights(Objective::kVelocity);
  c.target = target;
  return c;
}

struct Agreement {
  double max_input_difference = 0;
  double cost_ratio = 0;  // target's closed-loop stage cost over the host's
  int status_differences = 0;
};

double stage_cost_sum(const ClosedLoopResult& r) {
  double sum = 0;
  for (const StepRecord& s : r.steps) sum += s.cost;
  return sum;
}

Agreement agreement(const ClosedLoopResult& host, const ClosedLoopResult& target) {
  Agreement a;
  EXPECT_EQ(host.steps.size(), target.steps.size());
  for (std::size_t k = 0; k < std::min(host.steps.size(), target.steps.size()); ++k) {
    const Input<double> du = host.steps[k].input - target.steps[k].input;
    a.max_input_difference = std::max(a.max_input_difference, du.cwiseAbs().maxCoeff());
    a.status_differences += host.steps[k].solve_status != target.steps[k].solve_status;
    const StepRecord& s = target.steps[k];
    EXPECT_GT(s.solve_instructions, 0) << k;
    EXPECT_GT(s.step_instructions, s.solve_instructions) << k;  // the estimator and the update
    // Each iteration is timed: the longest is one of them, the fixed part the rest.
    EXPECT_GT(s.longest_iteration_instructions, 0) << k;
    EXPECT_LE(s.longest_iteration_instructions, s.solve_instructions) << k;
    EXPECT_GT(s.fixed_instructions, s.step_instructions - s.solve_instructions) << k;
    EXPECT_TRUE(std::isnan(host.steps[k].step_instructions)) << k;
  }
  a.cost_ratio = stage_cost_sum(target) / stage_cost_sum(host);
  return a;
}

ClosedLoopResult on(const char* target_name, const Controller& c, int mix_steps = 10) {
  const char* root = std::getenv("HST_FIRMWARE_ROOT");
  const TargetSpec& target = target_spec(target_name);
  const testing_support::TempDir dir;
  const PilOptions options{.firmware = controller_firmware(target, root ? root : "build", c),
                           // relative, as a campaign's folder may be
                           .dir = fs::relative(dir.path("link")),
                           .timeout_s = 120,
                           .mix_steps = mix_steps};
  return run_closed_loop_on_target(short_velocity_step(), c, 1, target, options);
}

// The first ten steps replayed for their mix (each step's count checked
// against SysTick's inside the run): at least a cycle an instruction,
// more when pessimistic.
void expect_cycles(const ClosedLoopResult& r) {
  EXPECT_EQ(r.target_mix_steps, 10);
  for (const auto& [nominal, pessimistic] :
       {std::pair{r.target_cpi.fixed, r.target_cpi_pessimistic.fixed},
        std::pair{r.target_cpi.iterations, r.target_cpi_pessimistic.iterations}}) {
    EXPECT_GE(nominal, 1.0);
    EXPECT_LT(nominal, 3.0);
    EXPECT_GT(pessimistic, nominal);
  }
}

ClosedLoopResult on_host(const Controller& c) {
  const auto solver = c.make_solver();
  return run_closed_loop(short_velocity_step(), c, 1, *solver);
}

TEST(ProcessorInTheLoop, FollowsTheHostInDoubleOnTheM7) {
  const Controller c = controller("projected_newton", "{}", ControllerTarget::kCortexM7);
  const ClosedLoopResult host = on_host(c);
  const ClosedLoopResult target = on("cortex-m7", c);
  ASSERT_EQ(target.status, RunStatus::kOk) << target.message;
  // The configuration's own firmware, its RAM in parts.
  const ClosedLoopResult::Footprint& f = target.target_footprint;
  EXPECT_GT(f.flash_bytes, 10e3);
  EXPECT_GT(f.static_ram_bytes, 0);
  EXPECT_GT(f.storage_bytes, 1e3);  // the kernel: problem, estimator, minimiser
  EXPECT_GT(f.peak_stack_bytes, 1e3);
  expect_cycles(target);
  const Agreement a = agreement(host, target);
  EXPECT_LT(a.max_input_difference, 1e-10);
  EXPECT_NEAR(a.cost_ratio, 1.0, 1e-12);
  EXPECT_EQ(a.status_differences, 0);
}

// The float runs differ where the two compilers round differently (the Arm
// build may fuse multiply-adds): projected_newton to float's rounding, the
// paper's sweeps more, through their central differences (measured
// 2026-12-24: 1.5e-6 and 2.1e-4 in u, 4e-7 and 1.3e-5 in the cost).
TEST(ProcessorInTheLoop, FollowsTheHostsFloatRunOnTheM4F) {
  const struct {
    const char* solver;
    double input_tolerance, cost_tolerance;
  } cases[] = {{"projected_newton", 1e-5, 2e-6}, {"coordinate_newton", 1e-3, 1e-4}};
  for (const auto& [solver, input_tolerance, cost_tolerance] : cases) {
    const Controller c = controller(solver, "{precision: single, initial_guess: warm_start}",
                                    ControllerTarget::kCortexM4F);
    const ClosedLoopResult host = on_host(c);
    const ClosedLoopResult target = on("cortex-m4f", c);
    ASSERT_EQ(target.status, RunStatus::kOk) << solver << ": " << target.message;
    expect_cycles(target);
    const Agreement a = agreement(host, target);
    EXPECT_LT(a.max_input_difference, input_tolerance) << solver;
    EXPECT_NEAR(a.cost_ratio, 1.0, cost_tolerance) << solver;
    EXPECT_EQ(a.status_differences, 0) << solver;
  }
}

// A deadline on the target's clock stops projected_newton's solves: each
// such step says time_limit, ran past the deadline by less than an
// iteration and the solve's own set-up, and applies a finite input.
TEST(ProcessorInTheLoop, TheDeadlineStopsASolveOnTheTarget) {
  Controller c = controller("projected_newton", "{precision: single, initial_guess: warm_start}",
                            ControllerTarget::kCortexM4F);
  c.budget.max_wall_time_s = 0.4e-3;
  const double deadline = c.budget.max_wall_time_s * target_spec("cortex-m4f").clock_hz;
  const ClosedLoopResult target = on("cortex-m4f", c, 0);
  ASSERT_EQ(target.status, RunStatus::kOk) << target.message;
  int stopped = 0;
  for (const StepRecord& s : target.steps) {
    EXPECT_TRUE(s.input.allFinite());
    if (s.solve_status != SolveStatus::kTimeLimit) {
      EXPECT_LE(s.solve_instructions, deadline + s.longest_iteration_instructions);
      continue;
    }
    ++stopped;
    EXPECT_GT(s.solve_instructions, deadline);
    EXPECT_LT(s.solve_instructions, deadline + 2 * s.longest_iteration_instructions);
  }
  EXPECT_GT(stopped, 0);
}

// The firmware refuses a set-up for the other target, and the host says
// what QEMU printed.
TEST(ProcessorInTheLoop, TheOtherTargetsFirmwareIsRefused) {
  const Controller c =
      controller("projected_newton", "{precision: single}", ControllerTarget::kCortexM7);
  const char* root = std::getenv("HST_FIRMWARE_ROOT");
  const testing_support::TempDir dir;
  const PilOptions options{
      .firmware = controller_firmware(target_spec("cortex-m4f"), root ? root : "build", c),
      .dir = dir.path("link"),
      .timeout_s = 60};
  EXPECT_THROW(
      {
        try {
          run_closed_loop_on_target(short_velocity_step(), c, 1, target_spec("cortex-m7"), options);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("another target"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
}

// A firmware holds the horizons of its storage: N = 5 is refused by the
// _long one, which a controller of N = 20 takes.
TEST(ProcessorInTheLoop, TheLongFirmwareIsForLongHorizonsOnly) {
  Controller c =
      controller("projected_newton", "{precision: single}", ControllerTarget::kCortexM4F);
  const char* root = std::getenv("HST_FIRMWARE_ROOT");
  const TargetSpec& target = target_spec("cortex-m4f");
  c.ocp.horizon = 20;
  const fs::path long_firmware = controller_firmware(target, root ? root : "build", c);
  EXPECT_EQ(long_firmware.filename(), "hst_controller_projected_newton_single_long.elf");
  c.ocp.horizon = 5;
  const testing_support::TempDir dir;
  const PilOptions options{.firmware = long_firmware, .dir = dir.path("link"), .timeout_s = 60};
  try {
    run_closed_loop_on_target(short_velocity_step(), c, 1, target, options);
    ADD_FAILURE() << "the _long firmware ran N = 5";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("for N > 10"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hst::embedded
