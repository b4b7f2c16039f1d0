// The sweep as pure functions (config/sweep.hpp): fields and their
// assignments as an experiment gives them, the cartesian product of
// variants with their labels, the draws, and a variant's YAML on a copy.
#include "config/sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hst {
namespace {

using testing::ElementsAre;

std::vector<std::string> labels(const std::vector<Variant>& variants) {
  std::vector<std::string> out;
  for (const Variant& v : variants) out.push_back(v.label);
  return out;
}

TEST(Sweep, FieldsBecomeTheirAssignments) {
  YamlMap map(YAML::Load("sweep: {horizon: [5, 10], parameter_set: [stiff], "
                         "scenario.duration_s: [{label: short, value: 2}]}"),
              "experiments[0]");
  const std::vector<SweepField> fields = sweep_fields(map);
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[0].first, "horizon");
  ASSERT_EQ(fields[0].second.size(), 2u);
  EXPECT_EQ(fields[0].second[1].front().field, "horizon");
  EXPECT_EQ(fields[0].second[1].front().target, Assignment::Target::kController);
  // A parameter set is the plant's and the model's at once.
  ASSERT_EQ(fields[1].second.front().size(), 2u);
  EXPECT_EQ(fields[1].second.front()[0].field, "plant.parameters");
  EXPECT_EQ(fields[1].second.front()[1].field, "model_parameters");
  const Assignment& duration = fields[2].second.front().front();
  EXPECT_EQ(duration.target, Assignment::Target::kScenario);
  EXPECT_EQ(duration.field, "duration_s");
  EXPECT_EQ(duration.label, "short");
}

TEST(Sweep, VariantsAreTheCartesianProductInFieldOrder) {
  YamlMap map(YAML::Load("sweep: {horizon: [5, 10], solver.options: [{a: 1}], "
                         "scenario.duration_s: [{label: short, value: 2}]}"),
              "experiments[0]");
  std::vector<SweepField> fields = sweep_fields(map);
  fields.emplace_back("draw", draw_values(2));
  const std::vector<Variant> variants = expand_variants(fields);
  EXPECT_THAT(labels(variants),
              ElementsAre("horizon=5,solver.options={\"a\":1},scenario.duration_s=short,draw=1",
                          "horizon=5,solver.options={\"a\":1},scenario.duration_s=short,draw=2",
                          "horizon=10,solver.options={\"a\":1},scenario.duration_s=short,draw=1",
                          "horizon=10,solver.options={\"a\":1},scenario.duration_s=short,draw=2"));
  // Each variant carries every field's assignments; a draw sets two.
  EXPECT_EQ(variants[3].assignments.size(), 5u);
  EXPECT_THAT(labels(expand_variants({})), ElementsAre(""));
}

TEST(Sweep, AVariantsFieldsAreSetOnACopy) {
  const YAML::Node base = YAML::Load("{name: pn, solver: projected_newton, horizon: 5}");
  YamlMap map(YAML::Load("sweep: {horizon: [10], iterations: [3], scenario.duration_s: [2]}"),
              "experiments[0]");
  const std::vector<Variant> variants = expand_variants(sweep_fields(map));
  ASSERT_EQ(variants.size(), 1u);
  EXPECT_TRUE(sets_any(variants[0], Assignment::Target::kScenario));
  const YAML::Node yaml = with_fields(base, variants[0], Assignment::Target::kController);
  EXPECT_EQ(yaml["horizon"].as<int>(), 10);
  // `iterations` is the solver's own iteration option.
  EXPECT_EQ(yaml["options"]["max_iterations"].as<int>(), 3);
  EXPECT_FALSE(yaml["duration_s"]);
  EXPECT_EQ(base["horizon"].as<int>(), 5) << "the base is not changed";
}

TEST(Sweep, ALabelUsedTwiceInAFieldIsAnError) {
  YamlMap map(YAML::Load("sweep: {horizon: [{label: a, value: 5}, {label: a, value: 10}]}"),
              "experiments[0]");
  EXPECT_THROW(sweep_fields(map), ConfigError);
}

}  // namespace
}  // namespace hst
