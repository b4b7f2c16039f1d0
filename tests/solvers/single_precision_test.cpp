// Both solvers in single precision on the fixed instance set
// (instance_set.hpp): every answer judged in double, as the framework does.
// projected_newton must still converge, at float's threshold, to the best
// known cost; the paper's method must follow its own sweeps in double.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_error.hpp"
#include "instance_set.hpp"
#include "solvers/coordinate_newton.hpp"

namespace hst {
namespace {

using testing_support::instance_set;

// A relative excess over the reference cost of `reference`.
double excess(double cost, double reference) { return (cost - reference) / std::abs(reference); }

// Dense steps converge on every instance. Riccati steps in float stop
// above the optimum on a few, by more than float's threshold: their claims
// are refuted by projected Newton in double (Solver::verify_claim), and each
// refutation is real, the answer that far above the best known cost.
TEST(SinglePrecision, ProjectedNewtonConvergesOrIsRefutedTruly) {
  const double threshold = verified_decrease_threshold(Precision::kSingle, 1e-9);
  for (NewtonStep step : {NewtonStep::kDense, NewtonStep::kRiccati}) {
    ProjectedNewton single({.step = step, .precision = Precision::kSingle});
    double worst = 0.0;
    int refuted = 0;
    for (const auto& instance : instance_set()) {
      const SolveResult r = single.solve(*instance.ocp);
      const double above = excess(r.cost, instance.reference.cost);
      EXPECT_EQ(r.max_bound_violation, 0.0) << instance.name;
      EXPECT_LT(above, 1e-4) << instance.name;
      worst = std::max(worst, above);
      if (r.status == SolveStatus::kConverged) {
        EXPECT_LE(r.verified_decrease, threshold) << instance.name;
        EXPECT_LE(above, threshold) << instance.name << ": a claim the check let pass";
        continue;
      }
      ++refuted;
      EXPECT_EQ(r.status, SolveStatus::kNotConverged) << instance.name << ": " << r.message;
      EXPECT_GT(r.verified_decrease, threshold) << instance.name;
      EXPECT_GT(above, threshold) << instance.name << ": a refutation below the best known";
    }
    if (step == NewtonStep::kDense) {
      EXPECT_EQ(refuted, 0);
    }
    std::printf(
        "projected_newton %s single: worst excess over the best known %.2g, %d of %zu "
        "claims refuted\n",
        step == NewtonStep::kDense ? "dense" : "riccati", worst, refuted, instance_set().size());
  }
}

// Ten sweeps from zeros stop far from the optimum (the paper's method does
// not converge in ten sweeps), in both precisions: single must follow
// double's path, its J within 5 % of the distance double has still to go to
// the best known J*, or within 1e-5 J* where double is there.
TEST(SinglePrecision, TheCoordinateMethodFollowsItsDoubleSweeps) {
  CoordinateNewton in_double({});
  CoordinateNewton single({.precision = Precision::kSingle});
  for (const auto& instance : instance_set()) {
    const double best = instance.reference.cost;
    const SolveResult d = in_double.solve(*instance.ocp);
    const SolveResult s = single.solve(*instance.ocp);
    EXPECT_EQ(s.status, SolveStatus::kCompleted) << instance.name << ": " << s.message;
    EXPECT_EQ(s.max_bound_violation, 0.0) << instance.name;
    const double allowed = 0.05 * (d.cost - best) + 1e-5 * std::abs(best);
    EXPECT_LE(std::abs(s.cost - d.cost), allowed) << instance.name;
  }
}

// Weights of 1e34 make J overflow float (its largest is 3.4e38), not double.
TEST(SinglePrecision, ACostThatOverflowsFloatEndsTheSweepsAsANumericalError) {
  OcpDefinition d = instance_set().front().ocp->definition();
  for (double* w :
       {&d.cost.weights.w1, &d.cost.weights.w2, &d.cost.weights.w3, &d.cost.weights.w4}) {
    *w *= 1e34;
  }
  const Ocp ocp(d);
  EXPECT_EQ(CoordinateNewton({.precision = Precision::kSingle}).solve(ocp).status,
            SolveStatus::kNumericalError);
  EXPECT_EQ(CoordinateNewton({}).solve(ocp).status, SolveStatus::kCompleted);
}

// Eq. 15's step scales by 152 in float: 0.01 becomes 1.52, wider than u_M's box.
TEST(SinglePrecision, APerturbationWhoseStepLeavesTheBoxIsRefused) {
  EXPECT_NO_THROW(CoordinateNewton({.perturbation = 0.01}));
  try {
    CoordinateNewton({.perturbation = 0.01, .precision = Precision::kSingle});
    FAIL() << "a step of 1.52 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("step of 1.52"));
  }
}

}  // namespace
}  // namespace hst
