// Statistics across draws and seeds on records with known numbers: the
// summary's estimates and their bootstrap intervals (failure rates' exact
// Clopper-Pearson ones), the paired comparison on the same plants and seeds, the rank correlation with a drawn parameter, and groups
// of one run left out; the same records give the same intervals.
#include "results/robustness.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "results/record_json.hpp"
#include "results/schema.hpp"

namespace hst {
namespace {

using Json = nlohmann::ordered_json;

// A run record with what the statistics read.
Json record(const std::string& controller, int draw, unsigned seed, double rms,
            const std::string& status = "ok", double plant_C_H = 1.0) {
  return {{"definition",
           {{"experiment", "mc"},
            {"variant", "x=1,draw=" + std::to_string(draw)},
            {"scenario", {{"name", "velocity"}}},
            {"controller", {{"name", controller}}},
            {"seed", seed}}},
          {"resolved",
           {{"plant_parameter_values", {{"C_H", plant_C_H}, {"J_V", 0.2}}},
            {"model_parameter_values", {{"C_H", 1.0}, {"J_V", 0.2}}}}},
          {"status", status},
          {"summary", {{"rms_error_settled", rms}, {"deadline_misses", draw == 1 ? 2 : 0}}}};
}

// Controller a's error grows with the drawn C_H (draw d: C_H = d / 10) and
// is below b's on every draw but the last; one of b's runs lost the reference.
std::vector<Json> study() {
  std::vector<Json> runs;
  for (int d = 1; d <= 10; ++d) {
    runs.push_back(record("a", d, 1, 0.1 * d, "ok", 0.1 * d));
    runs.push_back(
        record("b", d, 1, d < 10 ? 0.1 * d + 0.5 : 0.5, d == 5 ? "lost_reference" : "ok", 0.1 * d));
  }
  runs.push_back(record("lonely", 1, 1, 3.0));  // one run: no spread, no row
  return runs;
}

// A table's rows as the files hold them.
template <typename Row>
std::vector<Json> json_rows(const std::vector<Row>& table) {
  std::vector<Json> rows;
  for (const Row& row : table) rows.push_back(hst::record::to_json(row));
  return rows;
}

const Json& row_of(const std::vector<Json>& rows, const std::string& configuration) {
  for (const Json& row : rows) {
    if (row["configuration"] == configuration) return row;
  }
  static const Json none;
  ADD_FAILURE() << "no row for " << configuration;
  return none;
}

TEST(Robustness, SummarisesEachConfigurationAcrossItsDrawsWithIntervals) {
  const std::vector<Json> summary = json_rows(robustness_tables(study()).summary);
  ASSERT_EQ(summary.size(), 2u);  // a and b; "lonely" has one run
  const Json& a = row_of(summary, "a [x=1]");
  EXPECT_EQ(a["runs"], 10);
  EXPECT_EQ(a["draws"], 10);
  EXPECT_EQ(a["seeds"], 1);
  EXPECT_NEAR(a["rms_settled_mean"].get<double>(), 0.55, 1e-12);
  EXPECT_NEAR(a["rms_settled_worst"].get<double>(), 1.0, 1e-12);
  EXPECT_LT(a["rms_settled_mean_ci_low"].get<double>(), 0.55);
  EXPECT_GT(a["rms_settled_mean_ci_high"].get<double>(), 0.55);
  EXPECT_GT(a["rms_settled_mean_ci_low"].get<double>(), 0.1);  // not the whole range
  EXPECT_LT(a["rms_settled_mean_ci_high"].get<double>(), 1.0);
  EXPECT_EQ(a["failure_rate"], 0.0);
  EXPECT_EQ(a["deadline_miss_rate"], 0.1);  // draw 1 missed
  const Json& b = row_of(summary, "b [x=1]");
  EXPECT_EQ(b["failure_rate"], 0.1);  // the lost reference counts
  // 1 of 10, Clopper-Pearson: 1 - 0.975^(1/10) and the printed 0.4450.
  EXPECT_NEAR(b["failure_rate_ci_low"].get<double>(), 1.0 - std::pow(0.975, 0.1), 1e-12);
  EXPECT_NEAR(b["failure_rate_ci_high"].get<double>(), 0.4450, 1e-4);
  EXPECT_EQ(a["failure_rate_ci_low"], 0.0);
}

TEST(Robustness, ComparesConfigurationsOnTheSameDrawsAndRanksParameters) {
  const hst::record::Robustness t = robustness_tables(study());
  ASSERT_EQ(t.pairs.size(), 1u);
  const Json pair = hst::record::to_json(t.pairs.front());
  EXPECT_EQ(pair["configuration_a"], "a [x=1]");
  EXPECT_EQ(pair["pairs"], 10);
  EXPECT_EQ(pair["a_better_fraction"], 0.9);
  EXPECT_NEAR(pair["mean_difference"].get<double>(), -0.5 * 0.9 + 0.5 * 0.1, 1e-12);
  EXPECT_LT(pair["mean_difference_ci_high"].get<double>(), 0.0);
  EXPECT_EQ(pair["distinguishable"], true);

  // a's error rises with C_H exactly; J_V does not vary and has no row.
  bool found = false;
  for (const Json& row : json_rows(t.sensitivity)) {
    EXPECT_NE(row["parameter"], "J_V");
    if (row["configuration"] == "a [x=1]" && row["parameter"] == "C_H") {
      EXPECT_NEAR(row["spearman_rho"].get<double>(), 1.0, 1e-12);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(Robustness, TwoConfigurationsThatCannotBeToldApartAreSaidToBe) {
  std::vector<Json> runs;
  const double noise[] = {0.03, -0.02, 0.01, -0.04, 0.02, -0.01, 0.04, -0.03};
  for (int d = 1; d <= 8; ++d) {
    runs.push_back(record("a", d, 1, 1.0 + noise[d - 1], "ok", 0.1 * d));
    runs.push_back(record("b", d, 1, 1.0 - noise[d - 1], "ok", 0.1 * d));
  }
  const std::vector<Json> pairs = json_rows(robustness_tables(runs).pairs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs.front()["distinguishable"], false);
  EXPECT_LT(pairs.front()["mean_difference_ci_low"].get<double>(), 0.0);
  EXPECT_GT(pairs.front()["mean_difference_ci_high"].get<double>(), 0.0);
}

TEST(Robustness, TheDrawIsTheVariantsLastPart) {
  using Split = std::pair<std::string, std::string>;
  EXPECT_EQ(schema::split_draw("draw=3"), Split("", "draw=3"));
  EXPECT_EQ(schema::split_draw("h=[3,10],draw=12"), Split("h=[3,10]", "draw=12"));
  EXPECT_EQ(schema::split_draw("x=1"), Split("x=1", ""));
  EXPECT_EQ(schema::split_draw("draw=3,x=1"), Split("draw=3,x=1", ""));  // not last: a sweep value
  EXPECT_EQ(schema::split_draw("x=draw=3a"), Split("x=draw=3a", ""));
  EXPECT_EQ(schema::split_draw("draw="), Split("draw=", ""));
}

TEST(Robustness, TheIntervalsAreReproducible) {
  EXPECT_EQ(hst::record::to_json(robustness_tables(study())).dump(),
            hst::record::to_json(robustness_tables(study())).dump());
}

}  // namespace
}  // namespace hst
