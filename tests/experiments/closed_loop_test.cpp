// Short closed-loop runs (Fig. 7): velocity and torque tracking with the
// paper's solver and Ipopt against the CVODE plant through the UKF, with
// sensor noise. Every loop removes most of the reference's change, the warm
// starts and exact solvers track better than the paper's zero start, inputs
// stay inside their bounds, and the same seed gives the same run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "config/solver_options_file.hpp"
#include "results/metrics.hpp"
#include "results/run_records.hpp"

namespace hst {
namespace {

// A ramp after one second, then a hold: 30 -> 50 rad/s or 8.5 -> 10 N m.
Scenario scenario_for(Objective objective) {
  Scenario s;
  s.name = "short";
  s.objective = objective;
  s.reference = objective == Objective::kVelocity ? Reference(30.0, {{1.0, 30.0}, {3.0, 50.0}})
                                                  : Reference(8.5, {{1.0, 8.5}, {3.0, 10.0}});
  s.duration_s = 6.0;
  s.settling_time_s = 2.0;
  s.plant_x0 = State<double>(1.0, 0.4, 1.4e6, 29.0);  // near rest in range 1
  s.estimate_x0 << 1.0, 0.4, 1.4e6, 29.0, 1.4e-6, 7.0;
  return s;
}

Controller controller_for(Objective objective, const char* solver, const char* options) {
  Controller c;
  c.name = solver;
  c.solver = read_solver_options(solver, YAML::Load(options));
  c.ocp.cost.objective = objective;
  c.ocp.cost.weights = paper_simulation_weights(objective);
  return c;
}

struct LoopCase {
  const char* name;
  Objective objective;
  const char* solver;
  const char* options;
};

void PrintTo(const LoopCase& c, std::ostream* out) { *out << c.name; }

const LoopCase kLoopCases[] = {
    {"velocity_ipopt", Objective::kVelocity, "ipopt", "{}"},
    {"velocity_coordinate_newton_warm", Objective::kVelocity, "coordinate_newton",
     "{sweeps: 10, initial_guess: warm_start}"},
    {"velocity_coordinate_newton_previous", Objective::kVelocity, "coordinate_newton",
     "{sweeps: 10, initial_guess: previous}"},
    {"velocity_coordinate_newton_paper", Objective::kVelocity, "coordinate_newton", "{sweeps: 10}"},
    {"torque_ipopt", Objective::kTorque, "ipopt", "{}"},
    {"torque_coordinate_newton_warm", Objective::kTorque, "coordinate_newton",
     "{sweeps: 10, initial_guess: warm_start}"},
    {"torque_coordinate_newton_paper", Objective::kTorque, "coordinate_newton", "{sweeps: 10}"}};

// Each case's loop, run once for every test that asks (seed 1).
const ClosedLoopSummary& summary_of(const LoopCase& c) {
  static std::map<std::string, ClosedLoopSummary> done;
  if (const auto it = done.find(c.name); it != done.end()) return it->second;
  const Scenario scenario = scenario_for(c.objective);
  const Controller controller = controller_for(c.objective, c.solver, c.options);
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  EXPECT_EQ(result.status, RunStatus::kOk) << c.name << ": " << result.message;
  EXPECT_EQ(result.steps.size(), 120u) << c.name;
  const ClosedLoopSummary summary = summarise(result, scenario, controller);
  std::cout << c.name << ": RMS error after settling " << summary.rms_error_settled
            << ", negative criterion " << summary.negative_criterion_fraction << "\n";
  return done.emplace(c.name, summary).first->second;
}

// The error of a controller that does nothing: the output held at its start
// (29 rad/s; the hydraulic torque of the start state, eq. 30) against the
// reference after settling, RMS over the scenario's steps.
double do_nothing_error(Objective objective) {
  const Scenario scenario = scenario_for(objective);
  const ModelCoefficients m(scenario.plant_parameters);
  const State<double>& x = scenario.plant_x0;
  const double held =
      objective == Objective::kVelocity ? x[kOmegaM] : hydraulic_torque(m, x, displacements(m, x));
  double sum = 0.0;
  int n = 0;
  for (double t = scenario.settling_time_s; t < scenario.duration_s; t += 0.05, ++n) {
    const double e = scenario.reference.at(t) - held;
    sum += e * e;
  }
  return std::sqrt(sum / n);
}

class ClosedLoop : public testing::TestWithParam<LoopCase> {};

// A loop that closes at all removes most of the reference's change within
// the settling time: its error after settling is below a quarter of doing
// nothing's (about 18 rad/s and 3.5 N m here). Not a measured figure: the
// comparisons below say how the configurations rank.
TEST_P(ClosedLoop, TracksAndKeepsInputsFeasible) {
  const LoopCase& c = GetParam();
  const ClosedLoopSummary& summary = summary_of(c);
  EXPECT_LT(summary.rms_error_settled, 0.25 * do_nothing_error(c.objective));
  EXPECT_EQ(summary.max_bound_violation, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Short, ClosedLoop, testing::ValuesIn(kLoopCases),
                         [](const auto& info) { return std::string(info.param.name); });

// The paper's zero start with 10 sweeps leaves a steady error that warm
// starts and exact solvers do not (docs/findings.md): each of those tracks at least
// twice as well as it, on the same scenario and seed.
TEST(ClosedLoopComparison, WarmStartsAndExactSolversRemoveTheZeroStartsSteadyError) {
  int compared = 0;
  for (const LoopCase& c : kLoopCases) {
    if (std::string(c.name).ends_with("_paper")) continue;
    const LoopCase& paper =
        *std::find_if(std::begin(kLoopCases), std::end(kLoopCases), [&](const LoopCase& p) {
          return p.objective == c.objective && std::string(p.name).ends_with("_paper");
        });
    EXPECT_LT(summary_of(c).rms_error_settled, 0.5 * summary_of(paper).rms_error_settled)
        << c.name << " against " << paper.name;
    ++compared;
  }
  EXPECT_EQ(compared, 5);
}

// The three starts, as the control kernel takes them: none, the previous
// solution shifted, the previous solution as it was.
TEST(ClosedLoop, EachStartHandsTheSolverItsGuess) {
  Controller c =
      controller_for(Objective::kVelocity, "coordinate_newton", "{initial_guess: previous}");
  EXPECT_EQ(c.start(), InitialGuess::kPrevious);
  EXPECT_TRUE(c.warm_start_rule().enabled);
  EXPECT_FALSE(c.warm_start_rule().shifted);
  c.solver = read_solver_options("coordinate_newton", YAML::Load("{initial_guess: warm_start}"));
  c.shift = Shift::kDropLast;
  EXPECT_TRUE(c.warm_start_rule().shifted);
  EXPECT_EQ(c.warm_start_rule().shift, Shift::kDropLast);
  c.warm_start = false;
  EXPECT_FALSE(c.warm_start_rule().enabled);

  // The solver starts from the guess and says which start it was.
  OcpDefinition d = c.ocp;
  d.x0 = State<double>(1.0, 0.4, 1.4e6, 29.0);
  d.reference = Eigen::VectorXd::Constant(d.horizon, 30.0);
  const Ocp ocp(d);
  const auto solver =
      make_solver(read_solver_options("projected_newton", YAML::Load("{initial_guess: previous}")));
  const Eigen::VectorXd guess = ocp.project(Eigen::VectorXd::Constant(ocp.num_variables(), 0.5));
  const SolveResult solved = solver->solve(ocp, guess);
  EXPECT_EQ(solved.initial_guess, InitialGuess::kPrevious);
  EXPECT_EQ(solved.initial_cost, ocp.cost(guess));
}

TEST(InputQuality, CountsVariationSignChangesAndTheLongestLargeAlternation) {
  // 0.5 still, a small wiggle, then 25 increments of 0.5 alternating, then still.
  std::vector<double> u{0.5, 0.5, 0.51, 0.5, 0.51};
  for (int k = 0; k < 25; ++k) u.push_back(k % 2 == 0 ? 0.9 : 0.4);
  u.push_back(u.back());
  const InputQuality q = input_quality(u);
  // The first large increment 0.51 -> 0.9 is 0.39, then 24 of 0.5.
  EXPECT_NEAR(q.total_variation, 0.03 + 0.39 + 24 * 0.5, 1e-12);
  EXPECT_EQ(q.sign_changes, 2 + 1 + 23);
  EXPECT_EQ(q.longest_alternation_steps, 25);
  EXPECT_EQ(q.longest_alternation_start, 4) << "from u[4] = 0.51, the first large increment";
  EXPECT_EQ(input_quality({0.1, 0.9, 0.1, 0.12, 0.9}).longest_alternation_steps, 2)
      << "a small increment breaks the alternation";
  EXPECT_EQ(input_quality({}).total_variation, 0.0);
  EXPECT_EQ(input_quality({0.5, 0.5, 0.51}).longest_alternation_start, -1) << "none large";
}

TEST(ClosedLoop, SameSeedGivesTheSameRunAndAnotherSeedAnother) {
  Scenario scenario = scenario_for(Objective::kVelocity);
  scenario.duration_s = 2.0;
  const Controller controller =
      controller_for(Objective::kVelocity, "coordinate_newton", "{initial_guess: warm_start}");
  const auto run = [&](unsigned seed) {
    const auto solver = controller.make_solver();
    return run_closed_loop(scenario, controller, seed, *solver);
  };
  const ClosedLoopResult a = run(7), b = run(7), other = run(8);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].state, b.steps[k].state) << k;
    EXPECT_EQ(a.steps[k].input, b.steps[k].input) << k;
    EXPECT_EQ(a.steps[k].measurement, b.steps[k].measurement) << k;
  }
  EXPECT_NE(a.steps.back().measurement, other.steps.back().measurement);
}

TEST(ClosedLoop, SummaryCountsDeadlineMissesAndEstimationErrors) {
  Scenario scenario = scenario_for(Objective::kVelocity);
  scenario.duration_s = 1.0;
  Controller controller =
      controller_for(Objective::kVelocity, "coordinate_newton", "{initial_guess: warm_start}");
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  // Deadlines no scheduling can reach or meet: an hour (a solve takes tens
  // of microseconds) and a picosecond (the clock itself takes longer).
  controller.budget.max_wall_time_s = 3600.0;
  const ClosedLoopSummary relaxed = summarise(result, scenario, controller);
  EXPECT_EQ(relaxed.deadline_misses, 0);
  controller.budget.max_wall_time_s = 1e-12;
  EXPECT_EQ(summarise(result, scenario, controller).deadline_misses, 20);
  // The estimate starts at the true state, so its errors stay small.
  EXPECT_TRUE(relaxed.estimation_rms_error.allFinite());
  EXPECT_LT(relaxed.estimation_rms_error[kOmegaM], 1.0);
  EXPECT_LT(relaxed.estimation_rms_error[kPressure], 2e5);

  // 40 steps from t = 1.5 s; after settling (t >= 2 s) u_P holds 0.2, then from
  // step 15 alternates 0.8 / 0.2: 25 large increments, the first from step 14.
  ClosedLoopResult chattering = result;
  chattering.steps.resize(40, result.steps.back());
  for (std::size_t k = 0; k < chattering.steps.size(); ++k) {
    chattering.steps[k].t = 1.5 + 0.05 * static_cast<double>(k);
    chattering.steps[k].input = Input<double>(1.0, k >= 15 && (k - 15) % 2 == 0 ? 0.8 : 0.2);
  }
  const ClosedLoopSummary flagged = summarise(chattering, scenario, controller);
  EXPECT_EQ(flagged.u_M.longest_alternation_steps, 0);
  EXPECT_EQ(flagged.longest_alternation_steps, 25);
  EXPECT_TRUE(flagged.chatter);
  EXPECT_DOUBLE_EQ(flagged.longest_alternation_start_s, chattering.steps[14].t);
  EXPECT_EQ(std::isnan(relaxed.longest_alternation_start_s), relaxed.longest_alternation_steps == 0)
      << "a start exactly when there is an alternation";
}

// The summary's suboptimality by hand: of the steps after settling (t >= 2 s)
// with a value, 0.0, 0.1, ..., 0.9 (the one before settling, 5.0, and the
// NaN left out): median the 5th smallest (index floor(0.5 * 9) = 4), 0.4;
// p95 index floor(0.95 * 9) = 8, 0.8; max 0.9. A run through the loop has
// them too: one sweep of the paper's method stops above the optimum.
TEST(ClosedLoop, SummarySuboptimalityIsOverTheSettledSteps) {
  Scenario scenario = scenario_for(Objective::kVelocity);
  scenario.duration_s = 0.5;
  const Controller controller =
      controller_for(Objective::kVelocity, "coordinate_newton", "{sweeps: 1}");
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  int measured = 0;
  for (const StepRecord& r : result.steps) measured += r.suboptimality > 1e-6;
  EXPECT_EQ(measured, static_cast<int>(result.steps.size()));

  ClosedLoopResult by_hand = result;
  by_hand.steps.resize(12, result.steps.back());
  for (std::size_t k = 0; k < by_hand.steps.size(); ++k) {
    by_hand.steps[k].t = k == 0 ? 1.9 : 2.0 + 0.05 * static_cast<double>(k - 1);
    by_hand.steps[k].suboptimality = 0.1 * static_cast<double>(k - 1);
  }
  by_hand.steps[0].suboptimality = 5.0;            // before settling
  by_hand.steps[11].suboptimality = std::nan("");  // no verified optimum
  const ClosedLoopSummary s = summarise(by_hand, scenario, controller);
  EXPECT_NEAR(s.suboptimality_median, 0.4, 1e-12);
  EXPECT_NEAR(s.suboptimality_p95, 0.8, 1e-12);
  EXPECT_NEAR(s.suboptimality_max, 0.9, 1e-12);
}

TEST(ClosedLoop, TrajectoryCsvHasOneRowPerStepAndEveryColumn) {
  Scenario scenario = scenario_for(Objective::kVelocity);
  scenario.duration_s = 0.5;
  const Controller controller = controller_for(Objective::kVelocity, "coordinate_newton", "{}");
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  std::ostringstream csv;
  write_trajectory_csv(csv, result);
  std::istringstream lines(csv.str());
  std::string header, line;
  std::getline(lines, header);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  EXPECT_EQ(columns, 35);
  std::vector<std::string> names;
  std::stringstream header_cells(header);
  for (std::string cell; std::getline(header_cells, cell, ',');) names.push_back(cell);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << line;
    // Each column holds what its name says (u_M and u_P differ on every
    // step here: u_M in [eps_M, 1], u_P the pump's smaller setting).
    std::vector<std::string> fields;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    fields.resize(names.size());
    const StepRecord& r = result.steps[static_cast<std::size_t>(rows)];
    EXPECT_DOUBLE_EQ(std::stod(fields[column("u_M")]), r.input[kUM]) << rows;
    EXPECT_DOUBLE_EQ(std::stod(fields[column("u_P")]), r.input[kUP]) << rows;
    EXPECT_DOUBLE_EQ(std::stod(fields[column("omega_M_rad_s")]), r.state[kOmegaM]) << rows;
    EXPECT_DOUBLE_EQ(std::stod(fields[column("dp_Pa")]), r.state[kPressure]) << rows;
    EXPECT_NE(r.input[kUM], r.input[kUP]) << "the swap would not show";
    ++rows;
  }
  EXPECT_EQ(rows, 10);
}

TEST(ClosedLoop, PlantFailureEndsTheRunWithItsStatusAndTheData) {
  Scenario scenario = scenario_for(Objective::kVelocity);
  scenario.integrator.max_steps = 1;
  const Controller controller = controller_for(Objective::kVelocity, "coordinate_newton", "{}");
  const auto solver = controller.make_solver();
  const ClosedLoopResult result = run_closed_loop(scenario, controller, 1, *solver);
  EXPECT_EQ(result.status, RunStatus::kTooMuchWork);
  EXPECT_FALSE(result.message.empty());
  EXPECT_EQ(result.steps.size(), 1u);
}

}  // namespace
}  // namespace hst
