// A deadline on a counter the caller drives (TickDeadline, solvers/solver.hpp:
// SysTick on the targets, where no steady_clock runs) stops projected Newton
// and the paper's sweeps as the wall-time deadline does, across the
// counter's wrap.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/minimiser.hpp"
#include "tests/core/random_instances.hpp"

namespace hst {
namespace {

// A 24-bit counter that moves on by 1000 ticks at every read, from just
// below its wrap.
constexpr std::uint32_t kMask = 0xFFFFFFu;
std::uint32_t counter = 0;
std::uint32_t read_counter() { return counter = (counter + 1000) & kMask; }

SolveRequest request_with_ticks(const Ocp& ocp, std::uint32_t budget) {
  SolveRequest request;
  request.initial = ocp.project(Eigen::VectorXd::Zero(ocp.num_variables()));
  request.max_iterations = 100;
  counter = kMask - 1500;
  request.ticks = {.now = read_counter, .start = counter, .budget = budget, .mask = kMask};
  return request;
}

Ocp torque_instance() {
  std::mt19937 rng(21);
  return Ocp(testing_support::operating_point_definition(rng, Objective::kTorque,
                                                         Discretisation::kHeun, 5));
}

TEST(TickDeadline, StopsProjectedNewtonAtTheFirstTestPastIt) {
  const Ocp ocp = torque_instance();
  ProjectedNewtonOptions options;
  projected_newton::Minimiser<double, projected_newton::kFixedCapacity> minimiser(5, false,
                                                                                  options);
  SolveResult unlimited;
  SolveRequest request = request_with_ticks(ocp, 0);
  request.ticks = {};
  minimiser.run(ocp, request, unlimited);
  ASSERT_EQ(unlimited.status, SolveStatus::kConverged);
  ASSERT_GE(unlimited.iterations, 3);
  // Read before each iteration: 1000, 2000, 3000 ticks after the start, so
  // that a budget of 2500 stops the solve after two iterations, across the wrap.
  SolveResult stopped;
  minimiser.run(ocp, request_with_ticks(ocp, 2500), stopped);
  EXPECT_EQ(stopped.status, SolveStatus::kTimeLimit) << stopped.message;
  EXPECT_EQ(stopped.iterations, 2);
  EXPECT_EQ(ocp.max_bound_violation(stopped.u), 0.0);
}

TEST(TickDeadline, StopsThePapersSweeps) {
  const Ocp ocp = torque_instance();
  const CoordinateNewtonOptions options{.sweeps = 10};
  CoordinateSweep<double> sweep = sweep_for<double>(5, options);
  SolveResult stopped;
  run_sweeps(sweep, ocp, options, request_with_ticks(ocp, 2500), stopped);
  EXPECT_EQ(stopped.status, SolveStatus::kTimeLimit);
  EXPECT_LT(stopped.iterations, 10);
}

}  // namespace
}  // namespace hst
