// Verified convergence on the badly scaled and hostile instances a new user
// meets (docs/solvers.md, "Verified convergence"): torque with the paper's
// weights, N from 1 to 20, the three discretisations, the level term and
// pressure in Pa, Ts of 0.02 and 0.1 s, parameter overrides; cold and warm.
// For every registered solver: the bounds hold to 1e-12, and a `converged`
// result passes an independent, finer projected-gradient test and is within
// 1e-8 of the best known cost or a confirmed local minimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>

#include "config/solver_options_file.hpp"
#include "experiments/best_known.hpp"
#include "solvers/precision.hpp"
#include "solvers/stationarity_check.hpp"
#include "tests/core/random_instances.hpp"
#include "tests/solvers/registry_coverage.hpp"

namespace hst {
namespace {

struct Family {
  const char* name;
  Objective objective;
  Discretisation discretisation;
  int horizon;
  void (*modify)(OcpDefinition&);
};

void none(OcpDefinition&) {}
void level_in_pa(OcpDefinition& d) {
  d.cost.pressure_term = PressureTerm::kLevel;
  d.cost.pressure_unit = PressureUnit::kPa;
}
void rate_in_pa(OcpDefinition& d) { d.cost.pressure_unit = PressureUnit::kPa; }
void long_sample(OcpDefinition& d) { d.sampling_time_s = 0.1; }
void short_sample(OcpDefinition& d) { d.sampling_time_s = 0.02; }
void stiff_light(OcpDefinition& d) {
  d.parameters.C_H *= 0.5;
  d.parameters.J_V *= 0.6;
  d.parameters.d_V *= 2.0;
}

// The input-rate term on, as strong as the tracking term (stage_form.hpp's
// 6-state Riccati stages at N = 20).
void input_rate(OcpDefinition& d) {
  d.cost.weights.w_du_M = d.cost.weights.w_du_P = d.cost.weights.w1;
  d.previous_input << 0.8, 0.3;
}

const Family kFamilies[] = {
    {"torque_paper_N5", Objective::kTorque, Discretisation::kHeun, 5, none},
    {"torque_N8", Objective::kTorque, Discretisation::kHeun, 8, none},
    {"velocity_N8", Objective::kVelocity, Discretisation::kHeun, 8, none},
    {"velocity_N1", Objective::kVelocity, Discretisation::kRk4, 1, none},
    {"torque_euler_N10", Objective::kTorque, Discretisation::kEuler, 10, none},
    {"velocity_rk4_N20", Objective::kVelocity, Discretisation::kRk4, 20, none},
    {"torque_N20", Objective::kTorque, Discretisation::kHeun, 20, none},
    {"velocity_level_pa", Objective::kVelocity, Discretisation::kHeun, 5, level_in_pa},
    {"torque_rate_pa", Objective::kTorque, Discretisation::kHeun, 5, rate_in_pa},
    {"velocity_ts_0.1", Objective::kVelocity, Discretisation::kHeun, 5, long_sample},
    {"torque_ts_0.02", Objective::kTorque, Discretisation::kRk4, 5, short_sample},
    {"velocity_overrides", Objective::kVelocity, Discretisation::kHeun, 8, stiff_light},
    {"torque_input_rate_N5", Objective::kTorque, Discretisation::kHeun, 5, input_rate},
    {"velocity_input_rate_N20", Objective::kVelocity, Discretisation::kHeun, 20, input_rate},
};

struct Instance {
  std::string name;
  std::shared_ptr<const Ocp> ocp;
  std::optional<Eigen::VectorXd> warm;  // a point near the optimum, or none
  double best_known;
};

// Draws per family, seeded (HST_VERIFY_SEED replaces the seed, for fresh
// instances: a failure names its instance and can be replayed), each with
// its best known cost (experiments/best_known.hpp).
const std::vector<Instance>& instances() {
  static const std::vector<Instance> set = [] {
    std::vector<Instance> out;
    BestKnownSearch best_known;
    const char* seed = std::getenv("HST_VERIFY_SEED");
    std::mt19937 rng(seed ? static_cast<unsigned>(std::strtoul(seed, nullptr, 10)) : 4711u);
    for (const Family& f : kFamilies) {
      for (int draw = 0; draw < 2; ++draw) {
        OcpDefinition d = testing_support::operating_point_definition(rng, f.objective,
                                                                      f.discretisation, f.horizon);
        f.modify(d);
        auto ocp = std::make_shared<const Ocp>(d);
        const BestKnown best = best_known.find(*ocp);
        std::optional<Eigen::VectorXd> warm;
        if (draw == 1 && best.result) {  // within 0.05 of the optimum
          std::uniform_real_distribution<double> offset(-0.05, 0.05);
          Eigen::VectorXd u = best.result->u;
          for (Eigen::Index i = 0; i < u.size(); ++i) u[i] += offset(rng);
          warm = ocp->project(u);
        }
        const double cost =
            best.result ? best.result->cost : std::numeric_limits<double>::infinity();
        out.push_back({std::string(f.name) + (draw ? "_warm" : "_cold"), ocp, warm, cost});
      }
    }
    return out;
  }();
  return set;
}

// An independent check of a converged point, finer than the framework's: J
// along P(u - t g) at 80 step lengths from 1e-16 to 10 times the box.
double largest_gradient_arc_decrease(const Ocp& ocp, const Eigen::VectorXd& u) {
  Eigen::VectorXd g;
  const double J = ocp.cost_gradient(u, g);
  const double scale = g.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return 0.0;
  double best = J;
  for (int k = 0; k < 80; ++k) {
    const double length = std::pow(10.0, 1.0 - 17.0 * k / 79.0);
    best = std::min(best, ocp.cost(ocp.project(u - (length / scale) * g)));
  }
  return (J - best) / std::abs(J);
}

struct SolverCase {
  const char* name;
  const char* solver;
  const char* options;
};

void PrintTo(const SolverCase& c, std::ostream* out) { *out << c.name; }

const SolverCase kCases[] = {
    {"coordinate_newton_warm", "coordinate_newton",
     "{sweeps: 200, initial_guess: warm_start, step_tolerance: 1e-12}"},
    {"projected_newton", "projected_newton", "{}"},
    {"projected_newton_exact", "projected_newton", "{hessian: exact}"},
    {"projected_newton_riccati", "projected_newton", "{step: riccati}"},
    {"projected_newton_riccati_exact", "projected_newton", "{step: riccati, hessian: exact}"},
    {"ipopt", "ipopt", "{}"},
    {"ceres_levenberg_marquardt", "ceres", "{}"},
    {"ceres_dogleg", "ceres", "{trust_region_strategy: dogleg}"},
    {"nlopt_slsqp", "nlopt", "{algorithm: LD_SLSQP}"},
    {"nlopt_lbfgs", "nlopt", "{algorithm: LD_LBFGS}"},
};

class VerifiedConvergence : public testing::TestWithParam<SolverCase> {};

TEST_P(VerifiedConvergence, NoClaimFarFromTheOptimum) {
  const auto solver = make_solver(GetParam().solver, YAML::Load(GetParam().options));
  const auto local = make_solver("projected_newton", YAML::Node());
  int verified = 0, solved = 0;
  for (const Instance& instance : instances()) {
    const Ocp& ocp = *instance.ocp;
    const SolveResult r = solver->solve(ocp, instance.warm);
    ++solved;
    EXPECT_LE(r.max_bound_violation, 1e-12) << instance.name;
    if (r.status != SolveStatus::kConverged) continue;
    ++verified;
    EXPECT_LE(largest_gradient_arc_decrease(ocp, r.u), 1e-9) << instance.name << ": " << r.message;
    const double gap = (r.cost - instance.best_known) / std::abs(instance.best_known);
    if (gap > 1e-8) {  // then it must be a local minimum: a local solve finds nothing lower
      const SolveResult from_there = local->solve(ocp, r.u);
      EXPECT_GE(from_there.cost, r.cost * (1.0 - 1e-8))
          << instance.name << ": verified " << gap << " above the best known, but a local solve "
          << "lowers J from " << r.cost << " to " << from_there.cost;
    }
  }
  EXPECT_EQ(solved, static_cast<int>(instances().size()));
  // At least one claim checked: a solver that never claims convergence
  // would pass the loop above without a single check.
  EXPECT_GE(verified, 1) << GetParam().name << " claimed convergence on no instance";
  RecordProperty("verified", verified);
  std::cout << GetParam().name << ": " << verified << " of " << instances().size()
            << " verified converged\n";
}

INSTANTIATE_TEST_SUITE_P(Registered, VerifiedConvergence, testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(VerifiedConvergence, CoversEveryRegisteredSolver) {
  testing_support::expect_every_registered_solver_in(kCases);
}

// Single precision at every horizon (the N = 120 torque case among
// them): a float answer's `converged` must hold in double, where a full
// double projected Newton solve from it finds no decrease beyond float's
// threshold; every other answer says that it did not converge.
TEST(VerifiedConvergence, SinglePrecisionClaimsHoldInDoubleAtEveryHorizon) {
  const double threshold = verified_decrease_threshold(Precision::kSingle, kVerifiedDecrease);
  const auto in_double = make_solver("projected_newton", YAML::Node());
  std::mt19937 rng(4711);
  int claims = 0, answers = 0;
  for (int horizon : {5, 40, 120, 200}) {
    OcpDefinition d = testing_support::operating_point_definition(rng, Objective::kTorque,
                                                                  Discretisation::kHeun, horizon);
    d.reference.setConstant(12.0);  // a flat torque reference, as in the N = 120 case
    const Ocp ocp(d);
    for (const char* options : {"{precision: single}", "{precision: single, step: riccati}"}) {
      const SolveResult r =
          make_solver("projected_newton", YAML::Load(options))->solve(ocp, std::nullopt);
      ++answers;
      if (r.status != SolveStatus::kConverged) {
        EXPECT_EQ(r.status, SolveStatus::kNotConverged) << horizon << " " << options;
        continue;
      }
      ++claims;
      const SolveResult polished = in_double->solve(ocp, r.u);
      EXPECT_LE((r.cost - polished.cost) / std::abs(r.cost), threshold)
          << "N = " << horizon << " " << options << ": " << r.message;
    }
  }
  std::cout << "single precision: " << claims << " of " << answers << " answers claim converged\n";
}

// Single precision on every hostile instance, cold and warm, with both
// steps: a float `converged` (most of them on the float certificate,
// minimiser.hpp) holds in double against the best known cost; any other
// answer says it did not converge.
TEST(VerifiedConvergence, SinglePrecisionClaimsHoldOnEveryHostileInstance) {
  const double threshold = verified_decrease_threshold(Precision::kSingle, kVerifiedDecrease);
  int claims = 0, certified = 0, answers = 0;
  for (const char* options : {"{precision: single}", "{precision: single, step: riccati}"}) {
    const auto solver = make_solver("projected_newton", YAML::Load(options));
    for (const Instance& instance : instances()) {
      const SolveResult r = solver->solve(*instance.ocp, instance.warm);
      ++answers;
      if (r.status != SolveStatus::kConverged) {
        EXPECT_EQ(r.status, SolveStatus::kNotConverged) << options << " " << instance.name;
        continue;
      }
      ++claims;
      certified += r.message.find("the Newton model, its rounding bounded") != std::string::npos;
      EXPECT_LE((r.cost - instance.best_known) / std::abs(instance.best_known), threshold)
          << options << " " << instance.name << ": " << r.message;
    }
  }
  EXPECT_GT(certified, 0) << "the float certificate never decided";
  std::cout << "single precision on the hostile instances: " << claims << " of " << answers
            << " claim converged, " << certified << " on the float certificate\n";
}

// projected_newton, the method the paper's problem was measured with, must
// verify on every one of them, with either Hessian.
TEST(VerifiedConvergence, ProjectedNewtonVerifiesOnEveryHostileInstance) {
  ASSERT_GE(instances().size(), 20u) << "the families above, cold and warm";
  for (const char* options : {"{hessian: gauss_newton}", "{hessian: exact}", "{step: riccati}",
                              "{step: riccati, hessian: exact}"}) {
    const auto solver = make_solver("projected_newton", YAML::Load(options));
    for (const Instance& instance : instances()) {
      const SolveResult r = solver->solve(*instance.ocp, instance.warm);
      EXPECT_EQ(r.status, SolveStatus::kConverged)
          << options << " " << instance.name << ": " << r.message;
      EXPECT_LE((r.cost - instance.best_known) / std::abs(instance.best_known), 1e-8)
          << options << " " << instance.name;
    }
  }
}

}  // namespace
}  // namespace hst
