// A controller's `target:` names a target, and only what its firmware runs:
// projected_newton or coordinate_newton with the options it takes, N within
// its storage, a wall-time budget only as projected_newton's deadline.
#include "config/controller_file.hpp"

#include <gtest/gtest.h>

#include "core/config_error.hpp"

namespace hst {
namespace {

Controller parsed(const std::string& text) {
  return parse_controller(YAML::Load(text), "controllers[0]", Objective::kVelocity);
}

std::string refusal(const std::string& text) {
  try {
    parsed(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerTarget, NamesATargetTheFirmwareRuns) {
  EXPECT_EQ(parsed("{name: a, solver: projected_newton, target: cortex-m7}").target,
            ControllerTarget::kCortexM7);
  EXPECT_EQ(parsed("{name: a, solver: coordinate_newton, options: {sweeps: 3, precision: single},"
                   " target: cortex-m4f}")
                .target,
            ControllerTarget::kCortexM4F);
  EXPECT_EQ(parsed("{name: a, solver: ipopt}").target, ControllerTarget::kHost);
  // projected_newton's deadline, on the target's clock.
  EXPECT_EQ(parsed("{name: a, solver: projected_newton, budget: {max_wall_time_s: 0.01},"
                   " target: cortex-m7}")
                .budget.max_wall_time_s,
            0.01);
}

TEST(ControllerTarget, RefusesWhatTheFirmwareCannotRun) {
  EXPECT_NE(refusal("{name: a, solver: projected_newton, target: cortex-m9}").find("target"),
            std::string::npos);
  EXPECT_NE(refusal("{name: a, solver: ipopt, target: cortex-m7}").find("host only"),
            std::string::npos);
  EXPECT_NE(refusal("{name: a, solver: projected_newton, target: cortex-m4f}").find("single"),
            std::string::npos);
  EXPECT_NE(refusal("{name: a, solver: projected_newton, options: {hessian: exact},"
                    " target: cortex-m7}")
                .find("takes only max_iterations"),
            std::string::npos);
  EXPECT_NE(refusal("{name: a, solver: projected_newton, horizon: 21, target: cortex-m7}")
                .find("horizon 21"),
            std::string::npos);
  EXPECT_NE(refusal("{name: a, solver: coordinate_newton, budget: {max_wall_time_s: 0.01},"
                    " target: cortex-m7}")
                .find("only projected_newton takes a deadline"),
            std::string::npos);
}

}  // namespace
}  // namespace hst
