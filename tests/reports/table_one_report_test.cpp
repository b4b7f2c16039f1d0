// Table I of the report reads each run's resolved discretisation, not its
// variant label: a sweep over two fields and controllers that fix their own
// discretisation both land in the right columns. The results folder is
// written by hand with known numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reports/report.hpp"
#include "results/record_json.hpp"
#include "results/records.hpp"
#include "results/schema.hpp"
#include "tests/temp_file.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

void write(const fs::path& file, const Json& json) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << json.dump(1);
}

void write_run(const fs::path& folder, const std::string& id, const std::string& experiment,
               const std::string& controller, const std::string& variant,
               const std::string& discretisation, double rms_error, double natural_frequency = 11.5,
               double damping_ratio = std::nan("")) {
  Json resolved = {{schema::resolved::kObjective, "velocity"},
                   {schema::resolved::kDiscretisation, discretisation},
                   {schema::resolved::kSamplingTime, 0.05},
                   {schema::resolved::kModelNaturalFrequency, natural_frequency},
                   {schema::resolved::kDeadline, 0.05},
                   {schema::resolved::kUMBounds, {0.3, 1.0}}};
  if (std::isfinite(damping_ratio)) resolved[schema::resolved::kModelDampingRatio] = damping_ratio;
  auto summary = record::absent<record::ClosedLoopSummary>();  // by the record, as the runner
  summary.rms_error = rms_error;
  summary.rms_error_settled = rms_error / 2.0;
  write(folder / schema::file::kRuns / (id + ".json"),
        {{schema::key::kSchemaVersion, schema::kVersion},
         {schema::key::kId, id},
         {schema::key::kDefinition,
          {{"experiment", experiment},
           {"variant", variant},
           {"scenario", {{"name", "velocity_constant"}}},
           {"controller", {{"name", controller}}},
           {"seed", 1}}},
         {schema::key::kResolved, resolved},
         {schema::key::kStatus, schema::status::kOk},
         {schema::key::kMessage, ""},
         {schema::key::kSummary, record::to_json(summary)}});
}

// A complete campaign's manifest, without provenance figures.
void write_manifest(const fs::path& folder, const std::string& campaign) {
  write(folder / schema::file::kManifest,
        {{schema::key::kSchemaVersion, schema::kVersion},
         {schema::key::kCampaign, campaign},
         {schema::key::kConfigHash, "0123456789ab"},
         {schema::key::kStatus, schema::status::kComplete},
         {schema::key::kProvenance, {{"versions", Json::object()}, {"machine", Json::object()}}},
         {schema::key::kConfig, Json::object()}});
}

// The report of `folder`, as the Markdown written beside report.html.
std::string report_markdown(const testing_support::TempDir& dir, const fs::path& folder) {
  report::ReportOptions options;
  options.html = dir.path("report.html");
  report::write_report(folder, options);
  std::ifstream in(dir.path("report.md"));
  return {std::istreambuf_iterator<char>(in), {}};
}

// A number as a label (no trailing zeros).
std::string fmt_for_test(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The Markdown line of the Table I row that starts with `label`.
std::string table_one_row(const std::string& markdown, const std::string& label) {
  const auto section = markdown.find("Table I: discretisation");
  if (section == std::string::npos) return "no Table I section";
  const auto at = markdown.find("| " + label + " |", section);
  if (at == std::string::npos) return "no row " + label;
  return markdown.substr(at, markdown.find('\n', at) - at);
}

TEST(TableOneReport, ReadsTheResolvedDiscretisation) {
  const testing_support::TempDir dir;
  const fs::path folder = dir.path("results");
  write_manifest(folder, "table_one");
  // A sweep over two fields: the horizon keeps its rows apart.
  write_run(folder, "cl-1", "sweep", "pn", "discretisation=euler,horizon=5", "euler", 0.4);
  write_run(folder, "cl-2", "sweep", "pn", "discretisation=rk4,horizon=5", "rk4", 0.2);
  write_run(folder, "cl-3", "sweep", "pn", "horizon=10,discretisation=euler", "euler", 0.3);
  write_run(folder, "cl-4", "sweep", "pn", "horizon=10,discretisation=rk4", "rk4", 0.1);
  // Controllers that fix their discretisation themselves, no sweep.
  write_run(folder, "cl-5", "fixed", "pn_heun", "", "heun", 0.25);
  write_run(folder, "cl-6", "fixed", "pn_rk4", "", "rk4", 0.15);
  // One discretisation only: not a Table I experiment.
  write_run(folder, "cl-7", "plain", "other", "", "heun", 9.0);

  const std::string markdown = report_markdown(dir, folder);

  // Columns: controller, scenario, experiment, estimator (not recorded here), seeds, Euler,
  // Euler-Heun, RK4, the two ratios to Euler-Heun, then settled.
  EXPECT_EQ(table_one_row(markdown, "pn [horizon=5]"),
            "| pn [horizon=5] | velocity_constant | sweep |  | 1 | 0.4 | n/a | 0.2 | n/a | n/a | "
            "0.2 | n/a | 0.1 |");
  EXPECT_EQ(table_one_row(markdown, "pn [horizon=10]"),
            "| pn [horizon=10] | velocity_constant | sweep |  | 1 | 0.3 | n/a | 0.1 | n/a | n/a | "
            "0.15 | n/a | 0.05 |");
  EXPECT_EQ(table_one_row(markdown, "pn_heun"),
            "| pn_heun | velocity_constant | fixed |  | 1 | n/a | 0.25 | n/a | n/a | n/a | n/a | "
            "0.125 | n/a |");
  EXPECT_EQ(table_one_row(markdown, "pn_rk4"),
            "| pn_rk4 | velocity_constant | fixed |  | 1 | n/a | n/a | 0.15 | n/a | n/a | n/a | "
            "n/a | 0.075 |");
  EXPECT_EQ(table_one_row(markdown, "other"), "no row other");
}

// A stiffness study (the model's natural frequency varies with the
// parameter set, the nominal rig from Table I's experiment): its own table of
// errors and ratios against omega_n Ts, and where the Euler / Euler-Heun
// ratio crosses the paper's 1.66.
TEST(TableOneReport, AStiffnessStudyGivesRatiosAgainstOmegaNTs) {
  const testing_support::TempDir dir;
  const fs::path folder = dir.path("results");
  write_manifest(folder, "stiffness");
  const std::string soft = ",parameter_set={\"C_H\":4e-12,\"J_V\":0.5}";
  write_run(folder, "cl-1", "stiff", "pn", "discretisation=euler" + soft, "euler", 0.3, 4.0);
  write_run(folder, "cl-2", "stiff", "pn", "discretisation=heun" + soft, "heun", 0.2, 4.0);
  // The nominal rig from another experiment (Table I's) joins the study.
  write_run(folder, "cl-3", "table", "pn", "discretisation=euler", "euler", 0.8, 8.0);
  write_run(folder, "cl-4", "table", "pn", "discretisation=heun", "heun", 0.4, 8.0);
  const std::string markdown = report_markdown(dir, folder);
  const std::string study = markdown.substr(markdown.find("### Stiffness"));
  // omega_n Ts, omega_n, Euler, Euler-Heun, RK4, Euler / Heun, RK4 / Heun.
  EXPECT_NE(study.find("| 0.2 | 4 | 0.3 | 0.2 | n/a | 1.5 | n/a |"), std::string::npos) << study;
  EXPECT_NE(study.find("| 0.4 | 8 | 0.8 | 0.4 | n/a | 2 | n/a |"), std::string::npos) << study;
  EXPECT_NE(study.find("crosses the paper's 1.66 at omega_n Ts between 0.2 and 0.4"),
            std::string::npos)
      << study;
  EXPECT_EQ(
      table_one_row(markdown, "pn"),
      "| pn | velocity_constant | table |  | 1 | 0.8 | 0.4 | n/a | 2 | n/a | 0.4 | 0.2 | n/a |")
      << "the one-rig experiment is Table I; the study over several rigs is not";
}

// Two stiffnesses times two damping ratios: one curve per damping ratio
// (never averaged together), the map's table, and the cell closest to the
// paper's ratios among those where Euler-Heun tracks within twice the
// paper's 0.2571 rad/s (not the one whose ratios are nearest but whose
// Euler-Heun loses the reference).
TEST(TableOneReport, ADampingStudyGivesOneCurvePerZetaAndAMap) {
  const testing_support::TempDir dir;
  const fs::path folder = dir.path("results");
  write_manifest(folder, "damping");
  struct Cell {
    double omega_n, zeta, euler, heun, rk4;
  };
  const Cell cells[] = {{4.0, 0.01, 0.6, 0.2, 0.18},
                        {8.0, 0.01, 1.2, 0.2, 0.2},
                        {4.0, 0.1, 0.33, 0.2, 0.17},    // closest: 1.65 and 0.85
                        {8.0, 0.1, 50.0, 30.0, 26.0}};  // 1.67 and 0.87, but Heun lost
  int id = 0;
  for (const Cell& cell : cells) {
    const std::string set =
        ",parameter_set=w" + fmt_for_test(cell.omega_n) + "z" + fmt_for_test(cell.zeta);
    for (const auto& [method, rms] : {std::pair{"euler", cell.euler}, std::pair{"heun", cell.heun},
                                      std::pair{"rk4", cell.rk4}}) {
      write_run(folder, "cl-" + std::to_string(++id), "map", "pn",
                std::string("discretisation=") + method + set, method, rms, cell.omega_n,
                cell.zeta);
    }
  }
  const std::string markdown = report_markdown(dir, folder);
  const std::string study = markdown.substr(markdown.find("### Stiffness"));
  EXPECT_NE(study.find("pn, velocity_constant, zeta 0.01: Table I's errors"), std::string::npos)
      << study;
  EXPECT_NE(study.find("pn, velocity_constant, zeta 0.1: Table I's errors"), std::string::npos);
  // omega_n Ts, omega_n, Euler, Euler-Heun, RK4, ratios: zeta 0.01 alone at 0.4.
  EXPECT_NE(study.find("| 0.4 | 8 | 1.2 | 0.2 | 0.2 | 6 | 1 |"), std::string::npos) << study;
  // The map: omega_n Ts, zeta, Euler / Heun, RK4 / Heun, Euler-Heun.
  EXPECT_NE(study.find("| 0.2 | 0.1 | 1.65 | 0.85 | 0.2 |"), std::string::npos) << study;
  EXPECT_NE(study.find("| 0.4 | 0.1 | 1.67 | 0.867 | 30 |"), std::string::npos) << study;
  EXPECT_NE(study.find("is omega_n Ts 0.2, zeta 0.1: Euler / Heun 1.65, RK4 / Heun 0.85, "
                       "Euler-Heun RMS 0.2 rad/s."),
            std::string::npos)
      << study;
}

}  // namespace
}  // namespace hst
