// Campaign files: expansion into runs with stable ids, and every kind of bad
// input failing at load time (not at run 37) with its YAML path and line.
#include "config/campaign_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/config_error.hpp"
#include "tests/campaign/small_campaign.hpp"
#include "tests/temp_file.hpp"

namespace hst {
namespace {

using testing::HasSubstr;
using testing_support::small_campaign;
using testing_support::small_campaign_with;
using testing_support::TempDir;

TEST(Campaign, ExpandsScenariosControllersSweepsAndSeeds) {
  const TempDir dir;
  const Campaign c = load_campaign(dir.write("c.yaml", small_campaign("out")));
  EXPECT_EQ(c.name, "small");
  // main: 2 scenarios x 2 controllers x 2 seeds; horizons: 1 x 1 x 2 values x 1 seed.
  ASSERT_EQ(c.closed_loop.size(), 10u);
  std::set<std::string> ids, variants;
  for (const ClosedLoopRun& run : c.closed_loop) {
    ids.insert(run.id);
    variants.insert(run.variant);
    EXPECT_EQ(run.id.size(), 15u) << run.id;
    EXPECT_EQ(run.id.rfind("cl-", 0), 0u) << run.id;
    EXPECT_EQ(run.id.find_first_not_of("0123456789abcdef", 3), std::string::npos) << run.id;
    if (run.variant == "horizon=10") {
      EXPECT_EQ(run.controller.ocp.horizon, 10);
    }
    if (run.scenario.name == "torque_short") {
      EXPECT_EQ(run.controller.ocp.cost.objective,
                Objective::kTorque);  // the paper's torque weights
      EXPECT_EQ(run.controller.ocp.cost.weights.w1,
                paper_simulation_weights(Objective::kTorque).w1);
    }
  }
  EXPECT_EQ(ids.size(), 10u);
  EXPECT_EQ(variants, (std::set<std::string>{"", "horizon=3", "horizon=10"}));
  ASSERT_EQ(c.problem_sets.size(), 1u);
  EXPECT_EQ(c.open_loop.size(), 2u);  // every controller on the one set
}

// Sweeps reach scenario fields (`scenario.`) and parameter sets (the
// plant's, the model's, or both with `parameter_set`); `draws: K` gives K
// random plant realisations. Each variant is its own run, and no variant
// leaks into the scenario or controller another experiment starts from.
TEST(Campaign, SweepsOverScenarioFieldsParameterSetsAndDraws) {
  const TempDir dir;
  const std::string extra =
      "  - name: noise\n"
      "    scenarios: [velocity_constant]\n"
      "    controllers: [newton]\n"
      "    seeds: [1]\n"
      "    sweep: {scenario.sensor.sigma_omega_rad_s: [0.0, 0.3]}\n"
      "  - name: both\n"
      "    scenarios: [velocity_constant]\n"
      "    controllers: [newton]\n"
      "    seeds: [1]\n"
      "    sweep: {parameter_set: [soft]}\n"
      "  - name: plant_only\n"
      "    scenarios: [velocity_constant]\n"
      "    controllers: [newton]\n"
      "    seeds: [1]\n"
      "    sweep: {scenario.plant.parameters: [soft]}\n"
      "  - name: draws\n"
      "    scenarios: [velocity_constant]\n"
      "    controllers: [newton]\n"
      "    seeds: [1, 2]\n"
      "    draws: 3\n"
      "  - name: budgets\n"
      "    scenarios: [velocity_constant]\n"
      "    controllers: [newton, paper]\n"
      "    seeds: [1]\n"
      "    sweep: {iterations: [30, 300]}\n";
  std::string text = small_campaign("out");
  text.replace(text.find("experiments:\n"), 13,
               "parameter_sets:\n  soft: {set: rostock_like, C_H: 3.0e-12}\nexperiments:\n");
  text.insert(text.find("open_loop:"), extra);
  const Campaign c = load_campaign(dir.write("c.yaml", text));
  const HstParameters nominal = rostock_like();
  std::set<double> drawn_C_H;
  std::set<std::string> ids;
  for (const ClosedLoopRun& run : c.closed_loop) {
    ids.insert(run.id);
    const double plant_C_H = run.scenario.plant_parameters.C_H;
    const double model_C_H = run.controller.ocp.parameters.C_H;
    if (run.experiment == "noise") {
      EXPECT_EQ(run.scenario.sigma_omega_rad_s,
                run.variant.find("0.3") != std::string::npos ? 0.3 : 0.0)
          << run.variant;
    } else if (run.experiment == "both") {
      EXPECT_EQ(plant_C_H, 3.0e-12);
      EXPECT_EQ(model_C_H, 3.0e-12);
    } else if (run.experiment == "plant_only") {
      EXPECT_EQ(plant_C_H, 3.0e-12);
      EXPECT_EQ(model_C_H, nominal.C_H);
    } else if (run.experiment == "budgets") {  // each solver's own iteration option
      const int budget = run.variant == "iterations=30" ? 30 : 300;
      if (const auto* paper = std::get_if<CoordinateNewtonOptions>(&run.controller.solver)) {
        EXPECT_EQ(paper->sweeps, budget) << run.variant;
      } else {
        EXPECT_EQ(std::get<ProjectedNewtonOptions>(run.controller.solver).max_iterations, budget);
      }
    } else if (run.experiment == "draws") {
      EXPECT_EQ(run.variant.rfind("draw=", 0), 0u) << run.variant;
      EXPECT_EQ(model_C_H, nominal.C_H);
      EXPECT_NE(plant_C_H, nominal.C_H);
      drawn_C_H.insert(plant_C_H);  // the same per draw for both seeds
    } else {                        // the small campaign's own experiments: untouched by the sweeps
      EXPECT_EQ(plant_C_H, nominal.C_H) << run.experiment << " " << run.variant;
      EXPECT_EQ(model_C_H, nominal.C_H) << run.experiment << " " << run.variant;
      EXPECT_EQ(run.scenario.sigma_omega_rad_s, 0.1) << run.experiment << " " << run.variant;
    }
  }
  EXPECT_EQ(drawn_C_H.size(), 3u);
  EXPECT_EQ(ids.size(), c.closed_loop.size());
  EXPECT_EQ(c.closed_loop.size(), 10u + 2u + 1u + 1u + 3u * 2u + 4u);
}

std::string error_of(const std::string& campaign_text) {
  const TempDir dir;
  try {
    load_campaign(dir.write("c.yaml", campaign_text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Campaign, DrawsOfANamedPerturbationAndBadSweepValuesAreRefused) {
  std::string named = small_campaign("out");
  const std::string short_run = "set: {duration_s: 0.5, settling_time_s: 0.2}";
  named.replace(named.find(short_run), short_run.size(),
                "set: {duration_s: 0.5, settling_time_s: 0.2, plant: {uncertainty: soft_heavy}}");
  named.insert(named.find("open_loop:"), "  - name: mc\n    draws: 2\n");
  const std::string drawn = error_of(named);
  EXPECT_THAT(drawn, HasSubstr("experiments[2].draws"));
  EXPECT_THAT(drawn, HasSubstr("named perturbation 'soft_heavy'"));

  EXPECT_THAT(error_of(small_campaign_with("out", "  - name: huge\n    draws: 30000\n")),
              HasSubstr("experiments[2]: the campaign would have 240010 closed-loop "
                        "runs, more than 100000"));

  const std::string sigma = error_of(small_campaign_with(
      "out", "  - name: bad\n    sweep: {scenario.sensor.sigma_dp_Pa: [1.0, -1.0]}\n"));
  EXPECT_THAT(sigma, HasSubstr("experiments[2].sweep"));
  EXPECT_THAT(sigma, HasSubstr("sigma_dp_Pa"));
  EXPECT_THAT(sigma, HasSubstr("variant scenario.sensor.sigma_dp_Pa=-1.0"));

  // An iteration budget is checked as the option it sets, by its solver's name for it.
  const std::string budget = error_of(small_campaign_with(
      "out", "  - name: budget\n    controllers: [paper]\n    sweep: {iterations: [10, 0]}\n"));
  EXPECT_THAT(budget, HasSubstr("options.sweeps"));
  EXPECT_THAT(budget, HasSubstr("variant iterations=0"));
}

// A sweep value may carry a label: the variant names it instead of the value,
// and the value is what the run uses.
TEST(Campaign, ALabelledSweepValueNamesItsVariant) {
  const TempDir dir;
  const Campaign c = load_campaign(dir.write(
      "c.yaml",
      small_campaign_with(
          "out",
          "  - name: rigs\n    scenarios: [velocity_constant]\n    controllers: [newton]\n"
          "    seeds: [1]\n    sweep:\n      parameter_set:\n"
          "        - {label: stiff, value: {set: rostock_like, C_H: 0.75e-12}}\n"
          "        - rostock_like\n")));
  std::vector<std::string> variants;
  for (const ClosedLoopRun& run : c.closed_loop) {
    if (run.experiment != "rigs") continue;
    variants.push_back(run.variant);
    if (run.variant == "parameter_set=stiff") {
      EXPECT_DOUBLE_EQ(run.scenario.plant_parameters.C_H, 0.75e-12);
      EXPECT_DOUBLE_EQ(run.controller.ocp.parameters.C_H, 0.75e-12);
    }
  }
  EXPECT_EQ(variants,
            (std::vector<std::string>{"parameter_set=stiff", "parameter_set=rostock_like"}));

  const auto rigs = [](const std::string& values) {
    return small_campaign_with("out",
                               "  - name: rigs\n    sweep:\n      parameter_set:\n" + values);
  };
  EXPECT_THAT(error_of(rigs("        - {label: a, value: rostock_like}\n"
                            "        - {label: a, value: rostock_like}\n")),
              HasSubstr("has the label 'a' twice"));
  EXPECT_THAT(error_of(rigs("        - {label: 'a,b', value: rostock_like}\n")),
              HasSubstr("sweep.parameter_set[0].label"));
  EXPECT_THAT(error_of(rigs("        - {label: a}\n")),
              HasSubstr("a labelled sweep value is {label: NAME, value: VALUE}"));
  EXPECT_THAT(error_of(rigs("        - {label: a, value: rostock_like, extra: 1}\n")),
              HasSubstr("extra"));
}

TEST(Campaign, IdsAreStableAndFollowTheDefinition) {
  const TempDir dir;
  const Campaign a = load_campaign(dir.write("a.yaml", small_campaign("out")));
  const Campaign b = load_campaign(dir.write("b.yaml", "# a comment\n" + small_campaign("other")));
  std::string changed = small_campaign("out");
  changed.replace(changed.find("sweeps: 10"), 10, "sweeps: 11");
  const Campaign c = load_campaign(dir.write("c.yaml", changed));
  int same = 0;
  for (std::size_t i = 0; i < a.closed_loop.size(); ++i) {
    EXPECT_EQ(a.closed_loop[i].id, b.closed_loop[i].id);
    same += a.closed_loop[i].id == c.closed_loop[i].id;
  }
  EXPECT_EQ(same, 6);  // only the four runs of the edited controller changed
}

std::string edited(const std::string& from, const std::string& to) {
  std::string text = small_campaign("out");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Campaign, ATypoInASolverOptionFailsAtLoadWithPathAndLine) {
  const std::string message = error_of(edited("sweeps: 10", "sweps: 10"));
  EXPECT_THAT(message, HasSubstr("c.yaml"));
  EXPECT_THAT(message, HasSubstr("controllers[1].options"));
  EXPECT_THAT(message, HasSubstr("did you mean 'sweeps'"));
  EXPECT_THAT(message, HasSubstr("line 18"));
}

TEST(Campaign, EveryKindOfBadInputIsNamed) {
  EXPECT_THAT(error_of(edited("controllers:", "controlers:")),
              HasSubstr("did you mean 'controllers'"));
  EXPECT_THAT(error_of(edited("solver: projected_newton", "solver: projected_newtn")),
              HasSubstr("controllers[0].solver: unknown solver 'projected_newtn' (did you mean "
                        "'projected_newton'?)"));
  EXPECT_THAT(error_of(edited("scenarios: [velocity_constant]", "scenarios: [velocity_constnt]")),
              HasSubstr("did you mean 'velocity_constant'"));
  EXPECT_THAT(error_of(edited("horizon: [3, 10]", "horizon: [3, 0]")),
              HasSubstr("horizon (line 26): must lie in [1, 200], got 0 (variant horizon=0)"));
  EXPECT_THAT(error_of(edited("horizon: [3, 10]", "horizon: []")),
              HasSubstr("needs a non-empty list"));
  EXPECT_THAT(error_of(edited("seeds: [1, 2]", "seeds: [1, two]")), HasSubstr("seeds"));
  EXPECT_THAT(error_of(edited("warm_start: false", "warm_start: maybe")), HasSubstr("warm_start"));
  EXPECT_THAT(error_of(edited("warm_start: false", "shift: sideways")),
              HasSubstr("shift (line 19): expected repeat_last or drop_last"));
  EXPECT_THAT(error_of(edited("velocity_constant.yaml", "velocity_missing.yaml")),
              HasSubstr("no such file"));
  EXPECT_THAT(error_of(edited("name: paper", "name: newton")), HasSubstr("defined twice"));
  EXPECT_THAT(
      error_of(edited("count: 3", "count: 0")),
      HasSubstr(
          "open_loop.problem_sets[0].random.count (line 31): must lie in [1, 100000], got 0"));
  EXPECT_THAT(error_of(edited("duration_s: 0.5\n    settling", "duration_s: -1\n    settling")),
              HasSubstr("scenarios[1]: duration_s"));
  EXPECT_THAT(error_of("campaign: [unclosed"), HasSubstr("YAML syntax error at line"));
}

// A campaign that would run nothing is refused, not run.
TEST(Campaign, AnEmptyListOfExperimentsIsRefused) {
  std::string text = small_campaign("out");
  const auto begin = text.find("experiments:\n"), end = text.find("open_loop:");
  text.replace(begin, end - begin, "experiments: []\n");
  EXPECT_THAT(error_of(text), HasSubstr("experiments (line 20): is empty"));
}

// Wherever a name stands, a list, a mapping or an empty name is a ConfigError
// naming the place, never an uncaught exception (error_of catches only
// ConfigError, so anything else fails the test).
TEST(Campaign, AListAMappingOrNothingWhereANameBelongsIsNamed) {
  const std::pair<std::pair<const char*, const char*>, const char*> cases[] = {
      {{"campaign: small", "campaign: [small]"}, "campaign (line 1): expected a name, got a list"},
      {{"campaign: small", "campaign: ''"}, "campaign (line 1): must not be empty"},
      // Found by fuzz/fuzz_campaign_file: text that is not UTF-8 cannot go into the records.
      {{"campaign: small", "campaign: sm\xb4ll"}, "campaign (line 1): is not UTF-8 text"},
      {{"sweep: {horizon: [3, 10]}", "sweep: {horizon: [3, 10], \"\xc0\xaf\": [1]}"},
       "experiments[1].sweep (line 26): is not UTF-8 text"},
      {{"output: out", "output: {a: 1}"}, "output (line 2): expected a name, got a mapping"},
      {{"name: newton", "name: [newton]"}, "controllers[0].name (line 14): expected a name"},
      {{"solver: projected_newton", "solver: [projected_newton]"},
       "controllers[0].solver (line 15): expected a name, got a list"},
      {{"scenarios: [velocity_constant]", "scenarios: [[velocity_constant]]"},
       "experiments[1].scenarios[0] (line 23): expected a name, got a list"},
      {{"controllers: [newton]", "controllers: [{newton: 1}]"},
       "experiments[1].controllers[0] (line 24): expected a name, got a mapping"},
      {{"controllers: [newton]", "controllers: ['']"},
       "experiments[1].controllers[0] (line 24): must not be empty"},
      {{"controllers: [newton]", "controllers: []"},
       "experiments[1].controllers (line 24): expected 'all' or a non-empty list of names"},
      {{"sweep: {horizon: [3, 10]}", "sweep: {horizon: [[3, 10]]}"},
       "controllers[0].horizon (line 26): expected an integer, got a list (variant "
       "horizon=[3,10])"},
      {{"sweep: {horizon: [3, 10]}", "sweep: {[horizon]: [3, 10]}"},
       "experiments[1].sweep (line 26): expected a name as key, got a list"},
      {{"sweep: {horizon: [3, 10]}", "sweep: {discretisation: [{a: 1}]}"},
       "controllers[0].discretisation (line 26): expected a name, got a mapping"},
      {{"set: {duration_s: 0.5,", "set: {[a]: 1, duration_s: 0.5,"},
       "scenarios[0].set (line 6): expected a name as key, got a list"},
      {{"name: random", "name: [random]"},
       "open_loop.problem_sets[0].name (line 30): expected a name, got a list"},
      {{"random: {count: 3, seed: 5}", "random: {count: [3], seed: 5}"},
       "random.count (line 31): expected an integer, got a list"},
      {{"random: {count: 3, seed: 5}", "random: {count: 3, seed: -5}"},
       "random.seed (line 31): must lie in [0, 2147483647], got -5"},
      {{"seeds: [1, 2]", "seeds: [1, 1e12]"},
       "seeds (line 3): expected integers in [0, 2147483647]"},
      // Found by fuzz/fuzz_campaign_file: a scenario entry that is a name, not a mapping.
      {{"  - name: torque_short", "  - just_a_name\n  - name: torque_short"},
       "scenarios[1]: top level (line 7): expected a mapping of key: value, got 'just_a_name'"},
      {{"random: {count: 3, seed: 5}", "random: [3]"},
       "open_loop.problem_sets[0].random (line 31): expected a mapping of key: value, got a list"},
      {{"repeats: 2", "repeats: 100000000"}, "open_loop.repeats (line 28): must lie in [1, 1000]"},
      // A scalar where a mapping belongs, at load (it was ignored or failed later).
      {{"set: {duration_s: 0.5, settling_time_s: 0.2}", "set: 5"},
       "scenarios[0].set (line 6): expected a mapping of key: value, got '5'"},
      // A bad value that `set:` brings is the campaign file's, at its line.
      {{"set: {duration_s: 0.5,", "set: {duration_s: -1,"},
       "scenarios[0].set: duration_s (line 6): must lie in (0, 3600] s"},
      {{"options: {sweeps: 10}", "options: 10"},
       "controllers[1].options (line 18): expected a mapping of key: value, got '10'"},
      {{"seeds: [1, 2]", "seeds: [1, 2]\nbudget: 5"},
       "budget (line 4): expected a mapping of key: value, got '5'"},
  };
  for (const auto& [edit, expected] : cases) {
    EXPECT_THAT(error_of(edited(edit.first, edit.second)), HasSubstr(expected)) << edit.second;
  }
}

// The verdict block resolves every default into the manifest's config, and
// refuses an unknown criterion, two kinds of margin and a margin of 0.
TEST(Campaign, TheVerdictBlockIsResolvedAndChecked) {
  const TempDir dir;
  const Campaign plain = load_campaign(dir.write("a.yaml", edited("controllers:", "controllers:")));
  EXPECT_EQ(plain.resolved["verdict"].dump(),
            R"({"criterion":"closed_loop_cost","margins":{"closed_loop_cost":{"relative":0.05},)"
            R"("tracking":{"relative":0.05}}})");
  const std::string block =
      "verdict:\n  criterion: tracking\n  margin: {tracking: {absolute: 0.01}}\n";
  const Campaign set =
      load_campaign(dir.write("b.yaml", block + edited("controllers:", "controllers:")));
  EXPECT_EQ(set.resolved["verdict"]["criterion"], "tracking");
  EXPECT_EQ(set.resolved["verdict"]["margins"]["tracking"]["absolute"], 0.01);
  EXPECT_EQ(set.resolved["verdict"]["margins"]["closed_loop_cost"]["relative"], 0.05);
  EXPECT_THAT(error_of("verdict: {criterion: cost}\n" + edited("controllers:", "controllers:")),
              HasSubstr("expected closed_loop_cost or tracking, got 'cost'"));
  EXPECT_THAT(error_of("verdict: {margin: {tracking: {relative: 0.1, absolute: 1}}}\n" +
                       edited("controllers:", "controllers:")),
              HasSubstr("give one of relative (of the best mean) or absolute"));
  EXPECT_THAT(error_of("verdict: {margin: {closed_loop_cost: {relative: 0}}}\n" +
                       edited("controllers:", "controllers:")),
              HasSubstr("must be positive and finite"));
  EXPECT_THAT(error_of("verdict: {margin: {trackin: {relative: 0.1}}}\n" +
                       edited("controllers:", "controllers:")),
              HasSubstr("did you mean 'tracking'"));
  EXPECT_TRUE(plain.notes.empty());
  // 500 %: valid, and said.
  const Campaign wide =
      load_campaign(dir.write("c.yaml", "verdict: {margin: {tracking: {relative: 5}}}\n" +
                                            edited("controllers:", "controllers:")));
  ASSERT_EQ(wide.notes.size(), 1u);
  EXPECT_THAT(wide.notes[0], HasSubstr("verdict.margin.tracking.relative: 5 is 500 % of the best"));
}

}  // namespace
}  // namespace hst
