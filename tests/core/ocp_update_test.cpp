// BasicOcp<T>::update_step: the next NMPC step's problem in place is the
// problem built afresh, to the last bit, in double and in float; another
// structure or a non-finite step is refused, and the problem is left as it
// was. (That it allocates nothing is tests/solvers/allocation_test.cpp's.)
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/ocp.hpp"
#include "tests/core/random_instances.hpp"

namespace hst {
namespace {

// Another step of `d`'s problem: a new x0, disturbances, reference window
// and previous input.
OcpDefinition next_step(OcpDefinition d, std::mt19937& rng) {
  std::uniform_real_distribution<double> scale(0.8, 1.2);
  d.x0 *= scale(rng);
  d.exogenous.q_U *= scale(rng);
  d.exogenous.tau_U *= scale(rng);
  d.reference *= scale(rng);
  d.previous_input = Input<double>(0.7, -0.2);
  return d;
}

template <typename T>
void expect_same_problem(const BasicOcp<T>& updated, const BasicOcp<T>& built, std::mt19937& rng) {
  const Eigen::VectorXd u = testing_support::random_interior_point(rng, Ocp(built.definition()));
  const VectorOf<T> v = u.cast<T>();
  VectorOf<T> g_updated, g_built;
  EXPECT_EQ(updated.cost_gradient(v, g_updated), built.cost_gradient(v, g_built));
  EXPECT_EQ(g_updated, g_built);
  EXPECT_EQ(updated.x0(), built.x0());
  EXPECT_EQ(updated.previous_input(), built.previous_input());
}

template <typename T>
void check_update(Objective objective) {
  std::mt19937 rng(31);
  OcpDefinition d =
      testing_support::operating_point_definition(rng, objective, Discretisation::kHeun, 5);
  d.cost.weights.w_du_M = d.cost.weights.w_du_P = d.cost.weights.w1;  // the previous input counts
  BasicOcp<T> ocp(d);
  for (int step = 0; step < 3; ++step) {
    const OcpDefinition next = next_step(ocp.definition(), rng);
    ASSERT_TRUE(ocp.has_structure_of(next));
    ocp.update_step(next);
    expect_same_problem(ocp, BasicOcp<T>(next), rng);
  }
}

TEST(OcpUpdate, TheProblemUpdatedInPlaceIsTheProblemBuiltAfresh) {
  for (const Objective objective : {Objective::kVelocity, Objective::kTorque}) {
    check_update<double>(objective);
    check_update<float>(objective);
  }
}

TEST(OcpUpdate, AnotherStructureOrANonFiniteStepIsRefusedAndNothingChanges) {
  std::mt19937 rng(5);
  const OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kTorque,
                                                                      Discretisation::kHeun, 5);
  BasicOcp<float> ocp(d);
  const auto refused = [&](OcpDefinition next, const char* what) {
    EXPECT_THROW(ocp.update_step(next), std::invalid_argument) << what;
    expect_same_problem(ocp, BasicOcp<float>(d), rng);
  };
  OcpDefinition other = d;
  other.horizon = 6;
  other.reference.resize(6);
  other.reference.setConstant(1.0);
  refused(other, "horizon");
  other = d;
  other.cost.weights.w1 *= 2;
  refused(other, "weights");
  other = d;
  other.parameters.C_H *= 2;
  refused(other, "parameters");
  other = d;
  other.sampling_time_s = 0.1;
  refused(other, "sampling time");
  other = d;
  other.discretisation = Discretisation::kRk4;
  refused(other, "discretisation");
  other = d;
  other.x0[2] = std::nan("");
  refused(other, "x0");
  other = d;
  other.reference[3] = INFINITY;
  refused(other, "reference");
}

}  // namespace
}  // namespace hst
