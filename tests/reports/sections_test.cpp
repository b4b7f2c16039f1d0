// Each report section's collect_<section>() on hand-made runs: what the
// section shows, computed without a results folder on disk or gnuplot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reports/campaign_section.hpp"
#include "reports/closed_loop_section.hpp"
#include "reports/configuration_section.hpp"
#include "reports/embedded_section.hpp"
#include "reports/failures_section.hpp"
#include "reports/open_loop_section.hpp"
#include "reports/precision_section.hpp"
#include "reports/recommendation_section.hpp"
#include "reports/robustness_section.hpp"
#include "reports/table_one_section.hpp"
#include "reports/target_loop_section.hpp"
#include "reports/timing_section.hpp"
#include "reports/verdict_section.hpp"
#include "results/record_json.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

using testing::ElementsAre;
using testing::IsEmpty;

// A closed-loop run of `configuration` (controller [variant]) on `scenario`
// with the summary's fields given; the plant's C_H drawn at `ratio` of the model's.
ClosedLoopRecord hand_made_run(const std::string& scenario, const std::string& controller,
                               const std::string& variant, unsigned seed,
                               const record::ClosedLoopSummary& summary, double ratio = 1.0) {
  ClosedLoopRecord run;
  run.scenario = scenario;
  run.controller = controller;
  run.variant = variant;
  run.experiment = "study";
  run.objective = "velocity";
  run.status = "ok";
  run.seed = seed;
  run.summary = summary;
  run.has_summary = true;
  run.record = {{"id", controller + variant + std::to_string(seed)},
                {schema::key::kSummary, record::to_json(summary)},
                {schema::key::kResolved,
                 {{schema::resolved::kPlantParameterValues, {{"C_H", ratio}, {"J_V", 2.0}}},
                  {schema::resolved::kModelParameterValues, {{"C_H", 1.0}, {"J_V", 2.0}}}}}};
  return run;
}

// A summary with the figures given and every other one absent, as the
// report reads a summary that lacks them.
using Summary = record::ClosedLoopSummary;
Summary summary_of(std::initializer_list<std::pair<double Summary::*, double>> figures) {
  Summary s = record::absent<Summary>();
  for (const auto& [field, value] : figures) s.*field = value;
  return s;
}

Summary rms(double value) { return summary_of({{&Summary::rms_error_settled, value}}); }

TEST(RobustnessSection, GroupsRowsBoxesWorstRunsPairsAndSensitivity) {
  ResultsFolder results;
  for (const auto& [draw, seed, a, b] :
       {std::tuple{"draw=1", 1u, 0.10, 0.30}, std::tuple{"draw=2", 1u, 0.20, 0.25}}) {
    results.runs.push_back(hand_made_run("velocity_constant", "pn", draw, seed, rms(a),
                                         draw == std::string("draw=1") ? 0.8 : 1.2));
    results.runs.push_back(hand_made_run("velocity_constant", "ipopt", draw, seed, rms(b)));
  }
  const auto summary_row = [](const char* configuration, double mean) {
    auto row = record::absent<record::RobustnessRow>();
    row.experiment = "study";
    row.scenario = "velocity_constant";
    row.configuration = configuration;
    row.runs = row.draws = 2;
    row.seeds = 1;
    row.rms_settled_mean = mean;
    row.rms_settled_mean_ci_low = mean - 0.01;
    row.rms_settled_mean_ci_high = mean + 0.01;
    row.failure_rate = row.failure_rate_ci_low = 0.0;
    row.failure_rate_ci_high = 0.84;
    return row;
  };
  const auto sensitivity = [](const char* parameter, double rho) {
    return record::RobustnessSensitivity{.experiment = "study",
                                         .scenario = "velocity_constant",
                                         .configuration = "pn",
                                         .parameter = parameter,
                                         .runs = 2,
                                         .spearman_rho = rho};
  };
  results.robustness = {.summary = {summary_row("pn", 0.15), summary_row("ipopt", 0.275)},
                        .pairs = {{.experiment = "study",
                                   .scenario = "velocity_constant",
                                   .configuration_a = "ipopt",
                                   .configuration_b = "pn",
                                   .pairs = 2,
                                   .a_better_fraction = 0.0,
                                   .mean_difference = 0.125,
                                   .distinguishable = false}},
                        .sensitivity = {sensitivity("J_V", 0.2), sensitivity("C_H", -0.9)}};

  const std::vector<RobustnessGroup> groups = collect_robustness(results);
  ASSERT_EQ(groups.size(), 1u);
  const RobustnessGroup& g = groups.front();
  EXPECT_EQ(g.unit, "rad/s");
  EXPECT_FALSE(g.torque);
  ASSERT_EQ(g.table.size(), 2u);
  EXPECT_THAT(g.table[0], testing::Contains("0.15 [0.14, 0.16]"));
  EXPECT_EQ(g.table[0][0], "1");
  EXPECT_EQ(g.table[1][1], "ipopt");
  // The boxes hold each configuration's runs, numbered as the table.
  ASSERT_EQ(g.boxes.size(), 2u);
  EXPECT_THAT(g.boxes[0], ElementsAre(0.10, 0.20));
  EXPECT_THAT(g.box_numbers, ElementsAre("1", "2"));
  // The worst run of pn is draw 2, whose C_H is 1.2 times the model's.
  ASSERT_EQ(g.worst.size(), 2u);
  EXPECT_EQ(g.worst[0][1], "draw=2");
  EXPECT_EQ(g.worst[0].back(), "C_H 1.2");
  EXPECT_EQ(g.worst[1].back(), "nominal");
  ASSERT_EQ(g.pairs.size(), 1u);
  EXPECT_EQ(g.pairs[0].back(), "no");
  // Strongest correlation first.
  ASSERT_EQ(g.sensitivity.size(), 1u);
  EXPECT_EQ(g.sensitivity[0][1], "C_H -0.9, J_V 0.2");
}

TEST(RobustnessSection, NothingToShowWithoutRepeatedConfigurations) {
  ResultsFolder results;
  EXPECT_TRUE(collect_robustness(results).empty());
  results.robustness = {};
  EXPECT_TRUE(collect_robustness(results).empty());
}

// Two controllers on one set, warm: pn solves both instances at medium
// tolerance, slsqp one of them at twice pn's time and claims a convergence
// the check refutes.
TEST(OpenLoopSection, TablesPerProfileClaimsAndPerformanceProfiles) {
  namespace col = schema::open_loop;
  ResultsFolder results;
  results.open_loop_summary.header = {
      col::kProblemSet,           col::kStart,       col::kProfile,
      col::kController,           col::kInstances,   col::kSuccessRate,
      col::kShiftedGeometricMean, col::kClaimed,     col::kVerified,
      col::kCorrectRate,          col::kLocalMinima, col::kPrematureStops};
  for (const char* profile : {"high", "medium", "low"}) {
    results.open_loop_summary.rows.push_back(
        {"harvested", "warm", profile, "pn", "2", "1", "1e-05", "2", "2", "1", "0", "0"});
    results.open_loop_summary.rows.push_back(
        {"harvested", "warm", profile, "slsqp", "2", "0.5", "0.001", "2", "1", "0.5", "0", "1"});
  }
  results.performance_ratios.header = {col::kProblemSet, col::kStart,    col::kProfile,
                                       col::kController, col::kInstance, col::kRatio};
  results.performance_ratios.rows = {{"harvested", "warm", "medium", "pn", "0", "1"},
                                     {"harvested", "warm", "medium", "pn", "1", "1"},
                                     {"harvested", "warm", "medium", "slsqp", "0", "2"},
                                     {"harvested", "warm", "medium", "slsqp", "1", ""},
                                     {"harvested", "warm", "high", "slsqp", "0", "8"}};

  const OpenLoopView view = collect_open_loop(results);
  ASSERT_TRUE(view.has_problem_sets);
  ASSERT_EQ(view.success.size(), 2u);
  EXPECT_THAT(view.success[1],
              ElementsAre("harvested", "warm", "slsqp", "2", "50 %", "50 %", "50 %"));
  EXPECT_EQ(view.speed[1][4], fmt_time(0.001) + " (1 of 2 at the penalty)");
  ASSERT_EQ(view.claims.size(), 2u);  // the medium profile's rows
  EXPECT_THAT(view.claims[1],
              ElementsAre("harvested", "warm", "slsqp", "2", "2", "1", "50 %", "0", "1"));
  ASSERT_EQ(view.panels.size(), 1u);
  EXPECT_EQ(view.panels[0].title, "harvested (warm start)");
  ASSERT_EQ(view.panels[0].curves.size(), 2u);
  const ProfileCurve& slsqp = view.panels[0].curves[1];
  EXPECT_THAT(slsqp.tau, ElementsAre(1.0, 2.0));
  EXPECT_THAT(slsqp.fraction, ElementsAre(0.0, 0.5));
  EXPECT_DOUBLE_EQ(view.tau_max, 3.0);  // 1.5 times the largest medium ratio
}

TEST(OpenLoopSection, NoProblemSetsNoTables) {
  const OpenLoopView view = collect_open_loop(ResultsFolder{});
  EXPECT_FALSE(view.has_problem_sets);
  EXPECT_TRUE(view.success.empty() && view.panels.empty());
}

// A trajectory of four steps at 1 s: the output off the reference by
// `error` from t = 2 s on (the settling time), S = -1 but +2 at t = 3 s,
// dp 1 bar, pump speed constant, solve times 1, 2, 3 and 4 ms.
Table trajectory(double error) {
  namespace col = schema::trajectory;
  Table t;
  t.header = {col::kTime,      col::kReference,  col::kOutput,   col::kAlphaM,
              col::kAlphaP,    col::kUM,         col::kUP,       col::kStabilityCriterion,
              col::kPumpSpeed, col::kLoadTorque, col::kPressure, col::kSolveTime};
  for (int k = 0; k < 4; ++k) {
    const double y = 100.0 + (k >= 2 ? error : 0.0);
    t.rows.push_back({std::to_string(k), "100", std::to_string(y), "1", "0.5", "1", "0.5",
                      k == 3 ? "2" : "-1", "150", "10", "1e5", std::to_string(1e-3 * (k + 1))});
  }
  return t;
}

ClosedLoopRecord run_with_trajectory(const std::string& controller, double error) {
  ClosedLoopRecord run = hand_made_run("velocity_constant", controller, "", 1, rms(error));
  run.trajectory = trajectory(error);
  run.record[schema::key::kDefinition] = {{"scenario", {{"settling_time_s", 2.0}}}};
  run.record[schema::key::kResolved][schema::resolved::kUMBounds] = {0.05, 1.0};
  run.record[schema::key::kResolved][schema::resolved::kDeadline] = 0.05;
  return run;
}

// Three controllers, one of them far off after settling: the error panel is
// scaled for the other two and says so; pn2 follows pn exactly and is drawn
// over it.
TEST(ClosedLoopSection, SeriesErrorPanelHiddenSeriesAndCriterionLocations) {
  ResultsFolder results;
  results.runs = {run_with_trajectory("pn", 0.1), run_with_trajectory("pn2", 0.1),
                  run_with_trajectory("far", 5.0)};
  const ClosedLoopView view = collect_closed_loop(results);
  ASSERT_EQ(view.figures.size(), 1u);
  const ScenarioFigure& f = view.figures.front();
  ASSERT_EQ(f.series.size(), 3u);
  const TrajectorySeries& pn = f.series[0];
  EXPECT_NEAR(pn.error[3], 0.1, 1e-12);
  EXPECT_NEAR(pn.settled_error, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(pn.pressure_bar[0], 1.0);
  EXPECT_DOUBLE_EQ(pn.criterion_magnitude[0], 1.0);
  EXPECT_TRUE(std::isnan(pn.criterion_positive[0]));
  EXPECT_DOUBLE_EQ(pn.criterion_positive[3], 2.0);
  EXPECT_FALSE(f.varying_disturbances);
  EXPECT_DOUBLE_EQ(f.lower_u_M, 0.05);
  EXPECT_NEAR(f.error_range, 0.12, 1e-12);
  EXPECT_EQ(f.clipped, "far (up to 5)");
  EXPECT_THAT(f.hidden, testing::HasSubstr("hidden under pn2's output"));
  EXPECT_THAT(f.hidden, testing::HasSubstr(": pn (0)"));
  EXPECT_EQ(view.runs.size(), 3u);
  EXPECT_TRUE(view.chatter.empty());
  // S > 0 only at the last step, which is not judged (no next reference): 0 of 3 holds.
  ASSERT_EQ(view.criterion_locations.size(), 3u);
  EXPECT_EQ(view.criterion_locations[0][2], "0 % of 3");
}

TEST(TimingSection, PooledDistributionsPerControllerAndTheDeadline) {
  ResultsFolder results;
  results.runs = {run_with_trajectory("pn", 0.1), run_with_trajectory("pn", 0.2)};
  const TimingView view = collect_timing(results);
  ASSERT_EQ(view.distributions.size(), 1u);
  const TimeDistribution& d = view.distributions.front();
  EXPECT_THAT(d.time, ElementsAre(1e-3, 1e-3, 2e-3, 2e-3, 3e-3, 3e-3, 4e-3, 4e-3, 4e-3));
  EXPECT_DOUBLE_EQ(d.fraction.back(), 1.0);
  EXPECT_THAT(view.deadlines, ElementsAre(0.05));
  ASSERT_EQ(view.rows.size(), 1u);
  EXPECT_EQ(view.rows[0][1], "8");
  EXPECT_TRUE(collect_timing(ResultsFolder{}).distributions.empty());
}

// A velocity run of `method` on a rig of natural frequency omega_n (Ts =
// 0.05 s), optionally of damping ratio zeta.
ClosedLoopRecord discretised_run(const std::string& experiment, const std::string& method,
                                 double rms_error, double omega_n, double zeta = std::nan("")) {
  ClosedLoopRecord run =
      hand_made_run("velocity_constant", "pn", "discretisation=" + method, 1,
                    summary_of({{&Summary::rms_error, rms_error},
                                {&Summary::rms_error_settled, rms_error / 2.0}}));
  run.experiment = experiment;
  run.discretisation = method;
  Json& resolved = run.record[schema::key::kResolved];
  resolved[schema::resolved::kModelNaturalFrequency] = omega_n;
  resolved[schema::resolved::kSamplingTime] = 0.05;
  resolved[schema::resolved::kEstimatorDiscretisation] = "heun";
  if (std::isfinite(zeta)) resolved[schema::resolved::kModelDampingRatio] = zeta;
  return run;
}

// Two one-rig experiments in Table I; over both rigs, the stiffness study,
// whose Euler / Heun ratio crosses the paper's 1.66 between them.
TEST(TableOneSection, TableIStiffnessStudyAndItsCrossing) {
  ResultsFolder results;
  results.runs = {
      discretised_run("table", "euler", 0.8, 8.0), discretised_run("table", "heun", 0.4, 8.0),
      discretised_run("soft", "euler", 0.3, 4.0), discretised_run("soft", "heun", 0.2, 4.0)};
  const TableOneView view = collect_table_one(results);
  // The paper's row, then one per one-rig experiment: soft's too.
  ASSERT_EQ(view.table.size(), 3u);
  EXPECT_EQ(view.table[0][8], "1.66");
  EXPECT_EQ(view.table[1][2], "soft");
  EXPECT_THAT(view.table[2], ElementsAre("pn", "velocity_constant", "table", "heun", "1", "0.8",
                                         "0.4", "n/a", "2", "n/a", "0.4", "0.2", "n/a"));
  ASSERT_EQ(view.stiffness.size(), 1u);
  const StiffnessStudy& study = view.stiffness.front();
  EXPECT_THAT(study.omega_Ts, ElementsAre(0.2, 0.4));
  EXPECT_THAT(study.euler_ratio,
              testing::Pointwise(testing::DoubleNear(1e-12), std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(study.crossing, "between 0.2 and 0.4");
  EXPECT_TRUE(view.maps.empty()) << "no damping ratios recorded";
}

// Two rigs at two damping ratios make a map; the closest cell to the
// paper's ratios is taken among those where Euler-Heun tracks.
TEST(TableOneSection, TheDampingMapsClosestCellTracks) {
  ResultsFolder results;
  // The last cell's ratios (1.67, 0.867) are the nearest, but Euler-Heun lost the reference.
  for (const auto& [omega_n, zeta, euler, heun, rk4] :
       {std::tuple{4.0, 0.01, 0.6, 0.2, 0.18}, std::tuple{8.0, 0.01, 1.2, 0.2, 0.2},
        std::tuple{4.0, 0.1, 0.33, 0.2, 0.17}, std::tuple{8.0, 0.1, 50.0, 30.0, 26.0}}) {
    results.runs.push_back(discretised_run("map", "euler", euler, omega_n, zeta));
    results.runs.push_back(discretised_run("map", "heun", heun, omega_n, zeta));
    results.runs.push_back(discretised_run("map", "rk4", rk4, omega_n, zeta));
  }
  const TableOneView view = collect_table_one(results);
  EXPECT_TRUE(view.table.empty()) << "several rigs: no Table I";
  EXPECT_EQ(view.stiffness.size(), 2u);  // one curve per damping ratio
  ASSERT_EQ(view.maps.size(), 1u);
  const DampingMap& map = view.maps.front();
  EXPECT_EQ(map.cells.size(), 4u);
  ASSERT_TRUE(map.closest.has_value());
  EXPECT_DOUBLE_EQ(map.closest->omega_Ts, 0.2);
  EXPECT_DOUBLE_EQ(map.closest->zeta, 0.1);
}

// A run of `controller` at an iteration limit, with its error and solve times.
ClosedLoopRecord timed_run(const std::string& controller, const std::string& limit, unsigned seed,
                           double rms_error, double median_s) {
  ClosedLoopRecord run = hand_made_run(
      "velocity_constant", controller, limit.empty() ? "" : "iterations=" + limit, seed,
      summary_of({{&Summary::rms_error_settled, rms_error},
                  {&Summary::solve_cpu_time_median_s, median_s},
                  {&Summary::solve_cpu_time_p99_s, 2.0 * median_s}}));
  Json& resolved = run.record[schema::key::kResolved];
  resolved[schema::resolved::kIterationLimit] = limit.empty() ? "100" : limit;
  resolved[schema::resolved::kSolver] = {{"options", {{"initial_guess", "warm_start"}}}};
  return run;
}

// The paper's sweeps at two budgets make one curve; Ipopt is slower and
// less accurate than the larger budget, so off the front; a repeated
// configuration and a plant draw are left out.
TEST(RecommendationSection, CurvesPerFamilyAndTheParetoFront) {
  ResultsFolder results;
  for (unsigned seed : {1u, 2u}) {
    results.runs.push_back(timed_run("sweeps", "5", seed, 0.3, 1e-5));
    results.runs.push_back(timed_run("sweeps", "20", seed, 0.1 * seed, 4e-5));
    results.runs.push_back(timed_run("ipopt", "", seed, 0.2, 1e-3));
    results.runs.push_back(timed_run("again", "", seed, 0.01, 1e-6));
  }
  results.runs.push_back(timed_run("sweeps", "5", 1, 0.0, 1e-9));
  results.runs.back().variant = "iterations=5,draw=1";
  const AccuracyView view =
      collect_accuracy(results, "velocity_constant", {{"again", "sweeps [iterations=5]"}});
  ASSERT_EQ(view.curves.size(), 2u);
  const std::vector<ComputePoint>& sweeps = view.curves[0];
  ASSERT_EQ(sweeps.size(), 2u);
  EXPECT_EQ(sweeps[0].limit, "5");
  EXPECT_NEAR(sweeps[1].rms, 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(sweeps[1].median, 4e-5);
  EXPECT_DOUBLE_EQ(sweeps[1].p99, 8e-5);
  EXPECT_EQ(sweeps[1].runs, 2);
  EXPECT_EQ(sweeps[0].start, "warm_start");
  EXPECT_TRUE(sweeps[0].pareto && sweeps[1].pareto);
  EXPECT_FALSE(view.curves[1][0].pareto);
  EXPECT_THAT(view.front_time, ElementsAre(1e-5, 4e-5));
  ASSERT_EQ(view.rows.size(), 3u);
  EXPECT_EQ(view.rows[2][0], "2");
  EXPECT_EQ(view.rows[2].back(), "");
  EXPECT_TRUE(collect_accuracy(results, "elsewhere", {}).curves.empty());
}

TEST(CampaignSection, FactsFromTheManifestAndTheRunsParameterSets) {
  ResultsFolder results;
  results.path = "results/demo";
  record::Provenance provenance;  // through the writer's field list
  provenance.date = "2026-12-22";
  provenance.machine = {.host = "h", .cpu_model = "EPYC", .cores = 2, .load_average_1min = 1};
  provenance.build.versions.ipopt = "3.14";
  results.manifest = {{"campaign", "demo"},
                      {"status", "complete"},
                      {"load_average_at_end", 1.5},
                      {"provenance", record::to_json(provenance)}};
  ClosedLoopRecord run = hand_made_run("velocity_constant", "pn", "", 1, rms(0.1));
  run.record[schema::key::kResolved][schema::resolved::kPlantParameters] = "rostock_like";
  run.record[schema::key::kResolved][schema::resolved::kModelParameters] = "nominal";
  results.runs = {run};
  results.notes = {"one note"};
  const CampaignView view = collect_campaign(results);
  ASSERT_EQ(view.facts.size(), 9u);
  EXPECT_THAT(view.facts[0], ElementsAre("campaign", "demo"));
  EXPECT_EQ(view.facts[5][1], "EPYC, 2 cores, load average 1 at start, 1.5 at end");
  EXPECT_EQ(view.facts[7][1], "model nominal, plant rostock_like");
  EXPECT_EQ(view.facts[8][1], "results/demo");
  EXPECT_THAT(view.notes, ElementsAre("one note"));
  results.manifest["provenance"]["machine"].erase("cores");
  const CampaignView lacking = collect_campaign(results);
  ASSERT_EQ(lacking.notes.size(), 2u);
  EXPECT_THAT(lacking.notes[1], testing::HasSubstr("(machine.cores is missing)"));
}

// A target's embedded/TARGET.json with two configurations, written by the
// writer and read by the reader: the cheaper one claims no convergence, so
// the pick is the other, which converges, passes and fits; on the second
// target nothing fits.
record::EmbeddedTarget target_run(const std::string& name, double worst_converging) {
  const auto configuration = [](const std::string& c, int converged, double worst) {
    return record::EmbeddedConfiguration{.configuration = c,
                                         .solves = 4,
                                         .passed = 4,
                                         .converged = converged,
                                         .median_instructions = worst / 2,
                                         .max_instructions = worst,
                                         .max_iterations = 7,
                                         .max_time_s = worst / 1e8,
                                         .max_share_of_ts = worst / 1e8 / 0.05,
                                         .fits = worst / 1e8 / 0.05 <= 0.5};
  };
  record::EmbeddedTarget t;
  t.target = name;
  t.qemu_machine = "mps2-an386";
  t.fpu = "single precision";
  t.clock_hz = 1e8;
  t.share_of_ts = 0.5;
  t.memory = {.flash_bytes = 2048,
              .static_ram_bytes = 512,
              .solver_storage_bytes = 1536,
              .heap_bytes_at_end = 4096,
              .peak_stack_bytes = 1024,
              .sbrk_calls_after_setup = 0};
  t.problem_sets = {{"ps-1 (harvest)", 4, ""}, {"ps-2 (long)", 0, "8 of N = 40, beyond N <= 10"}};
  t.configurations = {configuration("coordinate_newton single cold", 0, 1e5),
                      configuration("projected_newton single cold", 4, worst_converging)};
  std::vector<std::string> problems;
  const auto read = record::from_json<record::EmbeddedTarget>(record::to_json(t), problems);
  EXPECT_THAT(problems, IsEmpty());
  return read;
}

TEST(EmbeddedSection, RowsMemoryAndTheCheapestConfigurationThatMeetsTheRule) {
  ResultsFolder results;
  results.embedded_targets = {target_run("cortex-m4f", 3e5), target_run("cortex-m7", 2e7)};
  const EmbeddedView view = collect_embedded(results);
  ASSERT_EQ(view.solves.size(), 4u);
  EXPECT_THAT(view.solves[1], ElementsAre("cortex-m4f", "projected_newton single cold", "1.5e+05",
                                          "3e+05", "7", "3", "6 %", "yes", "4/4"));
  EXPECT_EQ(view.solves[3][7], "no");  // 2e7 instructions at 100 MHz: 200 ms
  ASSERT_EQ(view.memory.size(), 2u);
  // RAM: static + the solvers' storage + the peak stack.
  EXPECT_THAT(view.memory[0], ElementsAre("cortex-m4f", "mps2-an386", "single precision", "2 KiB",
                                          "3 KiB", "0.5 KiB", "1.5 KiB", "1 KiB", "0"));
  EXPECT_THAT(view.left_out, ElementsAre("cortex-m4f, ps-2 (long): 8 of N = 40, beyond N <= 10",
                                         "cortex-m7, ps-2 (long): 8 of N = 40, beyond N <= 10"));
  EXPECT_THAT(view.picks,
              ElementsAre("cortex-m4f: projected_newton single cold, the cheapest by its worst "
                          "of 4 solves (3e+05 instructions, at least 3 ms at 100 MHz) of the "
                          "configurations that converge on every solve, pass every host check and "
                          "take at most 50 % of their Ts",
                          "cortex-m7: none of the configurations converge on every solve, pass "
                          "every host check and take at most 50 % of their Ts"));
  EXPECT_TRUE(collect_embedded(ResultsFolder{}).solves.empty());
}

// A closed-loop run of a controller on `target`, its summary written by the
// writer and read by the reader: a step's fixed part of 1e5 instructions
// and `longest` an iteration, under `cap` (max_iterations, 0: none, whose
// bound counts 500). Only a run with `mix` measured its cycles an
// instruction: 2 outside the iterations and 3 in them, pessimistic.
ClosedLoopRecord target_loop_run(const std::string& name, const std::string& scenario, int cap,
                                 double longest, bool mix, double cost,
                                 const std::string& status = "ok") {
  record::ClosedLoopSummary summary = record::absent<record::ClosedLoopSummary>();
  summary.closed_loop_cost = cost;
  record::TargetSteps& t = summary.target;
  t.clock_hz = 1e8;
  t.sampling_time_s = 0.05;
  t.step_instructions_median = t.step_instructions_p999 = t.step_instructions_max = 2e5;
  t.solve_share_median = 0.5;
  t.fixed_instructions_max = 1e5;
  t.longest_iteration_instructions = longest;
  t.iteration_cap = cap > 0 ? cap + 1 : 501;
  t.bound_instructions = 1e5 + t.iteration_cap * longest;
  t.mix_steps = mix ? 3 : 0;
  t.cpi_fixed = t.cpi_iterations = mix ? 1.5 : std::nan("");
  t.cpi_fixed_pessimistic = mix ? 2 : std::nan("");
  t.cpi_iterations_pessimistic = mix ? 3 : std::nan("");
  t.capped_steps = 0;
  t.flash_bytes = 4096, t.static_ram_bytes = 512, t.storage_bytes = 1024;
  t.peak_stack_bytes = 512, t.ram_bytes = 2048;
  std::vector<std::string> problems;
  ClosedLoopRecord run = hand_made_run(
      scenario, name, "", 1,
      record::from_json<record::ClosedLoopSummary>(record::to_json(summary), problems));
  EXPECT_THAT(problems, IsEmpty());
  run.status = status;
  Json controller = {{"name", name}, {"solver", "projected_newton"}, {"target", "cortex-m4f"}};
  if (cap > 0) controller["options"] = {{"max_iterations", cap}};
  run.record["definition"] = {{"controller", controller}};
  return run;
}

TEST(TargetLoopSection, BoundsInTheConfigurationsCyclesAndTheCheapestThatFitsIsPicked) {
  ResultsFolder results;
  results.runs = {target_loop_run("pn_m4f", "a", 0, 1e4, true, 100),
                  target_loop_run("pn_m4f", "b", 0, 1e4, false, 200),
                  target_loop_run("pn_cap3_m4f", "a", 3, 1e4, true, 101),
                  target_loop_run("pn_cap3_m4f", "b", 3, 2e4, false, 198),
                  // Fits better, but a run failed.
                  target_loop_run("pn_cap1_m4f", "a", 1, 1e4, true, 150, "lost_reference"),
                  // No run measured its mix: no cycles, no fit.
                  target_loop_run("pn_cap2_m4f", "a", 2, 1e4, false, 100)};
  const TargetLoopView view = collect_target_loops(results);
  ASSERT_EQ(view.bounds.size(), 4u);
  // Sorted by key: cap1, cap2, cap3, uncapped. Capped at 3, the bound is
  // 1e5 + 4 x 2e4 instructions at most (run b), in cycles 1e5 x 2 + 4 x 2e4 x 3
  // = 4.4e5 pessimistic, 2.7e5 nominal: 4.4 ms at 100 MHz, 8.8 % of Ts.
  EXPECT_THAT(view.bounds[2],
              ElementsAre("cortex-m4f, pn_cap3_m4f", "1.8e+05", "1.5 / 1.5", "2 / 3",
                          "2.7e+05 - 4.4e+05", "2.7 - 4.4 at 100 MHz", "8.8 %", "yes"));
  EXPECT_EQ(view.bounds[1][6], "n/a");
  EXPECT_EQ(view.bounds[1][7], "no");
  EXPECT_EQ(view.bounds[3][7], "no");  // 501 iterations: 152 ms pessimistic, 3 Ts
  // The cap's closed-loop effect: 101 / 100 and 198 / 200, the larger in magnitude.
  EXPECT_EQ(view.steps[2][7], "0.01");
  EXPECT_EQ(view.steps[3][7], "n/a");
  EXPECT_THAT(view.picks,
              ElementsAre("cortex-m4f: pn_cap3_m4f in the loop, bounded at 4.4 ms at 100 MHz, "
                          "pessimistic (8.8 % of Ts)"));
}

// A run of `controller` with the resolved solver options and the summary.
ClosedLoopRecord precision_run(const std::string& controller, const std::string& precision,
                               unsigned seed, double cost, double error, double suboptimality,
                               const std::string& discretisation = "heun",
                               const std::string& variant = "") {
  ClosedLoopRecord run =
      hand_made_run("torque_constant", controller, variant, seed,
                    summary_of({{&Summary::closed_loop_cost, cost},
                                {&Summary::rms_error_settled, error},
                                {&Summary::suboptimality_median, suboptimality},
                                {&Summary::suboptimality_p95, 10 * suboptimality}}));
  run.record[schema::key::kResolved]["solver"] = {
      {"name", "projected_newton"}, {"options", {{"tolerance", 1e-8}, {"precision", precision}}}};
  run.record[schema::key::kResolved][schema::resolved::kDiscretisation] = discretisation;
  run.record[schema::key::kDefinition] = {{"variant", variant},
                                          {"scenario", {{"file", "torque_constant.yaml"}}},
                                          {"controller",
                                           {{"name", controller},
                                            {"solver", "projected_newton"},
                                            {"options", {{"precision", precision}}}}}};
  return run;
}

TEST(PrecisionSection, EachSingleRunBesideItsTwinInDouble) {
  ResultsFolder results;
  for (unsigned seed : {1u, 2u}) {
    results.runs.push_back(precision_run("pn", "double", seed, 100.0, 0.1, 0.0));
    results.runs.push_back(precision_run("pn_single", "single", seed, 101.0, 0.1, 1e-8 * seed));
  }
  results.runs.push_back(precision_run("pn_single", "single", 3, 500.0, 0.5, 1.0));  // no twin
  // Another discretisation is no twin, however alike the rest.
  results.runs.push_back(precision_run("pn_euler", "double", 1, 3000.0, 0.5, 1.0, "euler"));
  // The twin in double written without options at all.
  results.runs.push_back(precision_run("bare", "double", 6, 300.0, 0.3, 0.0));
  results.runs.back().record[schema::key::kDefinition]["controller"].erase("options");
  results.runs.push_back(precision_run("bare_single", "single", 6, 300.0, 0.3, 0.0));
  // A sweep over the precision: one controller, two variants, twins.
  for (const char* p : {"double", "single"}) {
    results.runs.push_back(precision_run("swept", p, 5, 200.0, 0.2, 0.0, "heun",
                                         std::string("options.precision=") + p));
  }
  results.runs[1].status = "lost_reference";
  const PrecisionView view = collect_precision(results);
  ASSERT_EQ(view.pairs.size(), 3u);
  EXPECT_THAT(view.pairs[0], ElementsAre("torque_constant", "pn_single / pn", "2", "101 / 100",
                                         "1 %", "0.1 / 0.1", "0 %", "1 / 0", "1.5e-08, 2e-07"));
  EXPECT_EQ(view.pairs[1][1], "bare_single / bare");
  EXPECT_EQ(view.pairs[2][1],
            "swept [options.precision=single] / swept [options.precision=double]");
  EXPECT_TRUE(collect_precision(ResultsFolder{}).pairs.empty());
}

TEST(FailuresSection, RunsNotOkFailedStepsAndOpenLoopSolves) {
  ResultsFolder results;
  ClosedLoopRecord lost = hand_made_run("torque_constant", "pn", "", 2, rms(9.0));
  lost.status = "lost_reference";
  lost.record["message"] = "lost at 3 s";
  ClosedLoopRecord failing = hand_made_run("torque_constant", "sweeps", "", 1, rms(0.1));
  failing.record["solver_failures"] = 3;
  failing.record["first_solver_failure"] = "step 4: max_iterations";
  failing.trajectory.header = {"solve_status"};
  failing.trajectory.rows = {
      {"converged"}, {"max_iterations"}, {"max_iterations"}, {"numerical_error"}};
  results.runs = {lost, failing};
  results.open_loop_runs = {
      {{"id", "ol-1"},
       {"status", "failed"},
       {"message", "no set"},
       {"definition", {{"problem_set", "h"}, {"controller", {{"name", "nl"}}}}},
       {"instances",
        {{{"success", false}, {"status", "max_iterations"}},
         {{"success", true}, {"status", "converged"}}}}}};
  const FailuresView view = collect_failures(results);
  ASSERT_EQ(view.runs.size(), 2u);
  EXPECT_EQ(view.runs[0][4], "lost_reference");
  EXPECT_EQ(view.runs[0][5], "lost at 3 s");
  EXPECT_EQ(view.runs[1][1], "open loop: h");
  ASSERT_EQ(view.steps.size(), 1u);
  EXPECT_EQ(view.steps[0][3], "3");
  EXPECT_EQ(view.steps[0][4], "max_iterations 2, numerical_error 1");
  ASSERT_EQ(view.instance_failures.size(), 1u);
  EXPECT_THAT(view.instance_failures[0], ElementsAre("nl", "max_iterations", "1"));
  EXPECT_TRUE(collect_failures(ResultsFolder{}).runs.empty());
}

// Each configuration and scenario once; plant draws left out; each
// parameter set's values once.
TEST(ConfigurationSection, ControllersScenariosAndParameterSetsOnce) {
  ResultsFolder results;
  for (unsigned seed : {1u, 2u}) {
    ClosedLoopRecord run = hand_made_run("velocity_constant", "pn", "", seed, rms(0.1));
    Json& resolved = run.record[schema::key::kResolved];
    resolved[schema::resolved::kHorizon] = 5;
    namespace w = schema::resolved::cost;
    resolved[schema::resolved::kCost] = {{w::kW1, 1},  {w::kW2, 0},  {w::kW3, 0},
                                         {w::kW4, 0},  {w::kP, 0.5}, {w::kWduM, 100000},
                                         {w::kWduP, 0}};
    resolved[schema::resolved::kPlantParameters] = "rostock_like";
    resolved[schema::resolved::kModelParameters] = "rostock_like";
    resolved[schema::resolved::kDuration] = 60.0;
    resolved[schema::resolved::kSettlingTime] = 2.0;
    resolved[schema::resolved::kSensorSigmaDp] = 3e4;
    resolved[schema::resolved::kSensorSigmaOmega] = 0.1;
    run.record[schema::key::kDefinition] = {
        {schema::definition::kScenario,
         {{schema::definition::kName, "velocity_constant"}, {"load_torque_Nm", 5}}}};
    results.runs.push_back(run);
  }
  results.runs.push_back(hand_made_run("velocity_constant", "pn", "draw=1", 1, rms(0.1)));
  results.manifest = {{"config", {{"source", {{"campaign", "demo"}}}}}};
  const ConfigurationView view = collect_configuration(results);
  ASSERT_EQ(view.controllers.size(), 1u);
  EXPECT_EQ(view.controllers[0][0], "pn (velocity)");
  EXPECT_THAT(view.controllers[0][5], testing::HasSubstr("p 0.5, w_du_M 100000, w_du_P 0"));
  ASSERT_EQ(view.scenarios.size(), 1u);
  // As it ran, and the file as written: every key the user gave, the name aside.
  EXPECT_THAT(view.scenarios[0],
              ElementsAre("velocity_constant", "60 s", "2 s", "3e+04 Pa, 0.1 rad/s", "rostock_like",
                          "{\"load_torque_Nm\":5}"));
  // The plant's values (C_H 1) and the model's (C_H 1) are one set's.
  ASSERT_EQ(view.parameters.size(), 1u);
  EXPECT_THAT(view.parameters[0], ElementsAre("rostock_like", "C_H 1, J_V 2"));
  EXPECT_THAT(view.source, testing::HasSubstr("\"campaign\": \"demo\""));
}

// A run for the verdict: its error, closed-loop cost and median solve time,
// and a definition that names the controller and seed.
ClosedLoopRecord judged_run(const std::string& controller, const std::string& variant,
                            unsigned seed, double error, double cost, double median_s) {
  ClosedLoopRecord run = hand_made_run("velocity_constant", controller, variant, seed,
                                       summary_of({{&Summary::rms_error_settled, error},
                                                   {&Summary::closed_loop_cost, cost},
                                                   {&Summary::solve_cpu_time_median_s, median_s}}));
  run.record[schema::key::kDefinition] = {{"controller", {{"name", controller}}}, {"seed", seed}};
  return run;
}

// Two configurations over four seeds, and a third that repeats the first
// under another variant: it is listed once, under the one it repeats. The
// faster configuration with the lower error and cost is recommended by
// both criteria; no plant draws, no robust verdict.
TEST(VerdictSection, ScenariosVerdictsOnSharedRunsWithRepeatsListedOnce) {
  ResultsFolder results;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    results.runs.push_back(judged_run("pn", "", seed, 0.10 + 0.001 * seed, 100.0 + seed, 1e-5));
    results.runs.push_back(judged_run("slow", "", seed, 0.20 + 0.001 * seed, 200.0 + seed, 1e-3));
    results.runs.push_back(
        judged_run("pn", "iterations=500", seed, 0.10 + 0.001 * seed, 100.0 + seed, 1e-5));
  }
  const std::vector<ScenarioVerdict> verdicts = collect_verdicts(results, ReportOptions{});
  ASSERT_EQ(verdicts.size(), 1u);
  const ScenarioVerdict& v = verdicts.front();
  EXPECT_EQ(v.anchor, "verdict-0");
  EXPECT_EQ(v.unit, "rad/s");
  EXPECT_THAT(v.same_as,
              ElementsAre(std::pair<const std::string, std::string>("pn [iterations=500]", "pn")));
  ASSERT_EQ(v.nominal.ranked.size(), 2u);
  for (const verdict::Criterion k : verdict::kCriteria) {
    const int recommended = v.nominal.of(k).recommended;
    ASSERT_GE(recommended, 0) << criterion_key(k);
    EXPECT_EQ(v.nominal.ranked[recommended].name, "pn") << criterion_key(k);
  }
  EXPECT_TRUE(v.robust.ranked.empty());
  EXPECT_EQ(v.nominal.evidence, verdict::Evidence::kStatistical);  // no sensor noise recorded

  // Runs that resolved a noise-free sensor repeat exactly: exact differences.
  for (ClosedLoopRecord& run : results.runs) {
    run.record[schema::key::kResolved][schema::resolved::kSensorSigmaDp] = 0.0;
    run.record[schema::key::kResolved][schema::resolved::kSensorSigmaOmega] = 0.0;
  }
  EXPECT_EQ(collect_verdicts(results, ReportOptions{}).front().nominal.evidence,
            verdict::Evidence::kDeterministic);
}

}  // namespace
}  // namespace hst::report::detail
