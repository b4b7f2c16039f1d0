// The host side of a target run without QEMU: which instances a run takes,
// when a configuration fits, and what the answers file must say.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "../core/random_instances.hpp"
#include "embedded/host/answer_check.hpp"
#include "embedded/host/target_instances.hpp"
#include "embedded/host/target_summary.hpp"
#include "solvers/coordinate_newton.hpp"
#include "tests/temp_file.hpp"

namespace hst::embedded {
namespace {

using testing::ElementsAre;
using testing::HasSubstr;

ProblemSet set_of(const std::string& name, int count, int horizon, double Ts = 0.05) {
  ProblemSet set{name, {}};
  for (int i = 0; i < count; ++i) {
    ProblemInstance instance;
    instance.source = name + " " + std::to_string(i);
    instance.definition.horizon = horizon;
    instance.definition.sampling_time_s = Ts;
    instance.definition.reference = Eigen::VectorXd::Zero(horizon);
    set.instances.push_back(instance);
  }
  return set;
}

TEST(TargetInstances, EverySetIsRunOrNamedAsLeftOutWithItsReason) {
  const std::vector<ProblemSet> sets = {set_of("short", 3, 5), set_of("eight", 2, 8),
                                        set_of("empty", 0, 5), set_of("long", 1, 40)};
  const std::vector<std::string> names = {"a", "b", "c", "d"};
  const LoadedInstances first = select_instances(sets, names, 0, 0);
  EXPECT_EQ(first.horizon, 5);
  EXPECT_EQ(first.instances.size(), 3u);
  ASSERT_EQ(first.sets.size(), 4u);
  EXPECT_EQ(first.sets[0].left_out, "");
  EXPECT_EQ(first.sets[1].left_out, "2 of N = 8, not this run's N = 5 (--horizon 8 runs them)");
  EXPECT_EQ(first.sets[2].left_out, "it has no instances");
  EXPECT_EQ(first.sets[3].left_out, "1 of N = 40, beyond the harness's N <= 10");

  const LoadedInstances eight = select_instances(sets, names, 0, 8);
  EXPECT_EQ(eight.instances.size(), 2u);
  EXPECT_EQ(eight.instances[0].source, "eight 0");

  const LoadedInstances limited = select_instances(sets, names, 2, 0);
  EXPECT_EQ(limited.instances.size(), 2u);
  EXPECT_EQ(limited.sets[0].left_out, "1 over --limit");
}

TEST(TargetInstances, NothingToRunSaysWhyForEachSet) {
  try {
    select_instances({set_of("empty", 0, 5), set_of("long", 2, 40)}, {"a", "b"}, 0, 0);
    FAIL() << "ran nothing without an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "no instance to run on the target: a: it has no instances; b: 2 of N = 40, beyond "
              "the harness's N <= 10");
  }
}

TEST(TargetInstances, MoreInstancesThanTheHarnessHoldsAreRefusedUpFront) {
  EXPECT_THROW(
      {
        try {
          select_instances({set_of("big", kMaxInstancesPerRun + 1, 5)}, {"a"}, 0, 0);
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("use --limit"));
          throw;
        }
      },
      std::runtime_error);
}

record::EmbeddedAnswer answer(double instructions, double Ts) {
  record::EmbeddedAnswer a;
  a.solver = "projected_newton";
  a.precision = "single";
  a.start = "warm";
  a.status = "converged";
  a.check = "ok";
  a.instructions = instructions;
  a.sampling_time_s = Ts;
  return a;
}

TEST(TargetSummary, EachSolveFitsItsOwnInstancesTs) {
  // 14 ms at 100 MHz: within half of 50 ms, not of 5 ms.
  const auto mixed = configurations({answer(1.4e6, 0.05), answer(1.4e6, 0.005)}, 1e8);
  ASSERT_EQ(mixed.size(), 1u);
  EXPECT_FALSE(mixed[0].fits);
  EXPECT_DOUBLE_EQ(mixed[0].max_share_of_ts, 2.8);
  const auto slow = configurations({answer(1.4e6, 0.05), answer(1.4e6, 0.05)}, 1e8);
  EXPECT_TRUE(slow[0].fits);
  EXPECT_DOUBLE_EQ(slow[0].max_share_of_ts, 0.28);
}

TEST(TargetSummary, CalibrationLoopsMustAgreeWithinOnePercent) {
  const double instructions[2] = {2e6, 2.1e6};
  double ticks[2] = {1e6, 1.05e6 * 1.005};
  EXPECT_DOUBLE_EQ(instructions_per_tick(ticks, instructions), 2.0);
  ticks[1] = 1.05e6 * 1.02;
  EXPECT_THROW(instructions_per_tick(ticks, instructions), std::runtime_error);
}

TEST(TargetSummary, AnswersOfAnotherTargetsHarnessAreRefused) {
  const testing_support::TempDir dir;
  const std::string file = dir.path("answers.bin");
  AnswersHeader header;
  header.built_for = static_cast<double>(TargetBuild::kCortexM4F);
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(&header), sizeof header);
  EXPECT_NO_THROW(read_answers(file, 0, target_spec("cortex-m4f"), "m4f.elf"));
  try {
    read_answers(file, 0, target_spec("cortex-m7"), "m4f.elf");
    FAIL() << "took the Cortex-M4F harness's answers as the M7's";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("m4f.elf was built for cortex-m4f, not cortex-m7"));
  }
}

// The paper's method in float, as the target would answer: its J within
// the instance's last-bit spread of the host's sweeps passes; a J 1e-3 off
// does not (the fixed 1e-2 of |J| that held before accepted it) on an
// operating point whose sweeps are not that sensitive.
TEST(AnswerCheck, TheSweepsAnswerIsHeldToItsInstancesLastBitSpread) {
  ProblemInstance instance;
  std::mt19937 rng(3);
  instance.definition = testing_support::operating_point_definition(rng, Objective::kVelocity,
                                                                    Discretisation::kHeun, 5);
  const Ocp ocp(instance.definition);
  const SolveResult host =
      CoordinateNewton({.precision = Precision::kSingle}).solve(ocp, std::nullopt);
  AnswerRecord a{};
  a.solver = static_cast<double>(TargetSolver::kCoordinateNewton);
  a.single = 1;
  a.status = static_cast<double>(host.status);
  const auto answer_at = [&](const Eigen::VectorXd& u) {
    for (Eigen::Index i = 0; i < u.size(); ++i) a.u[i] = u[i];
    return check_answer(ocp, instance, a, 1.0);
  };
  const CheckedAnswer same = answer_at(host.u);
  EXPECT_TRUE(same.passed) << same.detail;
  Eigen::VectorXd moved = host.u;
  const Eigen::Index pump = ocp.horizon();             // u_P,1: the input with most effect
  for (double step = 1e-4; step < 1.0; step *= 1.2) {  // until J is 1e-3 off
    moved = host.u;
    const double up = host.u[pump] + step;
    moved[pump] = up <= 1.0 ? up : host.u[pump] - step;
    if (std::abs(ocp.cost(moved) - host.cost) > 1e-3 * std::abs(host.cost)) break;
  }
  const CheckedAnswer off = answer_at(moved);
  EXPECT_GT(std::abs(off.cost - host.cost), 1e-3 * std::abs(host.cost));
  EXPECT_LT(std::abs(off.cost - host.cost), 1e-2 * std::abs(host.cost));
  EXPECT_FALSE(off.passed) << off.detail;
  a.status = static_cast<double>(SolveStatus::kNumericalError);  // the status must agree too
  EXPECT_FALSE(answer_at(host.u).passed);
}

// An answer given a deadline passes where its solve stopped after it, as
// time_limit; one that finished, or stopped before the deadline, fails.
TEST(AnswerCheck, ADeadlineAnswerPassesWhereTheDeadlineStoppedIt) {
  ProblemInstance instance;
  std::mt19937 rng(9);
  instance.definition = testing_support::operating_point_definition(rng, Objective::kTorque,
                                                                    Discretisation::kHeun, 5);
  const Ocp ocp(instance.definition);
  AnswerRecord a{};
  a.solver = static_cast<double>(TargetSolver::kProjectedNewton);
  a.single = 1;
  a.deadline_ticks = 500;
  const Eigen::VectorXd start = ocp.project(Eigen::VectorXd::Zero(ocp.num_variables()));
  for (Eigen::Index i = 0; i < start.size(); ++i) a.u[i] = start[i];
  const auto check = [&](SolveStatus status, double ticks) {
    a.status = static_cast<double>(status);
    a.ticks = ticks;
    return check_answer(ocp, instance, a, 40.0);
  };
  const CheckedAnswer stopped = check(SolveStatus::kTimeLimit, 530);
  EXPECT_TRUE(stopped.passed) << stopped.detail;
  EXPECT_EQ(stopped.deadline_instructions, 20000.0);
  EXPECT_THAT(stopped.detail, HasSubstr("stopped by its deadline of 2e+04 instructions"));
  EXPECT_FALSE(check(SolveStatus::kConverged, 530).passed);
  EXPECT_FALSE(check(SolveStatus::kTimeLimit, 400).passed);
}

}  // namespace
}  // namespace hst::embedded
