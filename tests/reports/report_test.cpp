// The report: rendered from a small results folder it has every section,
// one inlined SVG per expected figure and no NaN; headless Chromium loads it
// without console errors; a failed run, a missing file or a newer schema
// are said, not crashed on.
#include "reports/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "campaign/campaign_runner.hpp"
#include "config/campaign_file.hpp"
#include "reports/report_page.hpp"
#include "results/records.hpp"
#include "results/results_store.hpp"
#include "results/schema.hpp"
#include "tests/campaign/small_campaign.hpp"
#include "tests/temp_file.hpp"

namespace hst {
namespace {

// Report options that write the page to `html`, every other option at its default.
report::ReportOptions html_at(const std::filesystem::path& html) {
  report::ReportOptions options;
  options.html = html;
  return options;
}

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_support::small_campaign;
using testing_support::small_campaign_with;
using testing_support::TempDir;

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Checks on a page print the missing piece, not the page.
bool has(const std::string& page, const std::string& what) {
  return page.find(what) != std::string::npos;
}

// `word` standing alone (not inside a longer name), as a NaN printed would.
bool has_word(const std::string& text, const std::string& word) {
  const auto is_name = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  };
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool starts = at == 0 || !is_name(text[at - 1]);
    const bool ends = at + word.size() == text.size() || !is_name(text[at + word.size()]);
    if (starts && ends) return true;
  }
  return false;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The small campaign's results; the "paper" controller's solver throws, so
// its runs end as solver failures.
class Report : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const Campaign c = load_campaign(dir_->write("c.yaml", small_campaign(dir_->path("results"))));
    RunOptions options;
    options.make_solver = [](const Controller& controller) -> std::unique_ptr<Solver> {
      if (controller.name != "paper") return controller.make_solver();
      struct Throwing final : Solver {
        Throwing() : Solver("throwing", InitialGuess::kWarmStart, 1) {}
        void do_solve(const Ocp&, const SolveRequest&, SolveResult&) override {
          throw std::runtime_error("the back end fell over");
        }
      };
      return std::make_unique<Throwing>();
    };
    run_campaign(c, options);
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path results() { return dir_->path("results"); }
  static fs::path copy_of_results(const std::string& name) {
    const fs::path copy = dir_->path(name);
    fs::copy(results(), copy, fs::copy_options::recursive);
    return copy;
  }

  static TempDir* dir_;
};

TempDir* Report::dir_ = nullptr;

TEST_F(Report, HasEverySectionOneSvgPerFigureAndNoNan) {
  const TempDir out;
  const auto written = report::write_report(results(), html_at(out.path("r.html")));
  const std::string html = slurp(written.html);
  for (const char* id : {"header", "recommendation", "robustness", "closed-loop", "timing",
                         "open-loop", "table-i", "failures", "configuration"}) {
    EXPECT_TRUE(has(html, std::string("<h2 id=\"") + id + "\""))
        << std::string("<h2 id=\"") + id + "\"";
  }
  for (const char* part :
       {"Verified convergence", "Where the stability criterion (eq. 18) is positive",
        "chatter, longest alternation (steps)", "Controllers as they ran", "Parameter values",
        "Pareto front"}) {
    EXPECT_TRUE(has(html, part)) << part;
  }
  // Per scenario (two) accuracy against compute, the closed loop and the
  // spread over the two seeds; the solve-time distribution and the
  // performance profiles. No figure of tracking against the closed-loop
  // cost: it needs two configurations that meet the targets, and the
  // paper's cold sweeps fail them here.
  EXPECT_EQ(written.figures, 8);
  EXPECT_EQ(count(html, "<svg"), 8u);
  EXPECT_EQ(count(html, "</svg>"), 8u);
  for (const std::string tag : {"table", "figure", "p", "pre", "h2", "h3"}) {
    EXPECT_EQ(count(html, "<" + tag + ">") + count(html, "<" + tag + " "),
              count(html, "</" + tag + ">"))
        << tag;
  }
  for (const char* word : {"nan", "NaN", "inf", "Inf"}) {
    EXPECT_FALSE(has_word(html, word)) << word << " in the page";
  }
  EXPECT_TRUE(has(html, "rostock_like is an assumed parameter set"))
      << "rostock_like is an assumed parameter set";
  EXPECT_TRUE(has(html, "the back end fell over"))
      << "the back end fell over";  // the failures section
  for (const char* fetch : {"src=\"http", "href=\"http", "src='http", "href='http", "url(http"}) {
    EXPECT_FALSE(has(html, fetch)) << "the page fetches a resource: " << fetch;  // self-contained
  }
  const std::string markdown = slurp(written.markdown);
  EXPECT_THAT(markdown, HasSubstr("## Verdict"));
  EXPECT_THAT(markdown, HasSubstr("## Accuracy against compute, and the verdicts"));
  EXPECT_THAT(markdown, HasSubstr("| # | configuration | closed-loop cost [95 %] |"));
  EXPECT_TRUE(fs::exists(out.path("r_files/solve_time_cdf.gp")));  // the scripts are kept
}

// Headless Chromium loads the page and screenshots it; any console message
// (an error, an uncaught exception) is a failure. The check is first shown
// to catch a page that does log an error.
std::string chromium_console(const fs::path& page, const fs::path& screenshot) {
  const fs::path log = screenshot.string() + ".log";
  const std::string command =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--enable-logging=stderr --v=0 --window-size=1200,3000 --screenshot=" +
      screenshot.string() + " file://" + fs::absolute(page).string() + " >" + log.string() +
      " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << slurp(log);
  std::istringstream lines(slurp(log));
  std::string console;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") != std::string::npos) console += line + "\n";
  }
  return console;
}

TEST_F(Report, OpensInHeadlessChromiumWithoutConsoleErrors) {
  const TempDir out;
  const std::string bad = out.write("bad.html",
                                    "<!DOCTYPE html><html><body><script>"
                                    "console.error('boom');</script></body></html>");
  EXPECT_THAT(chromium_console(bad, out.path("bad.png")), HasSubstr("boom"));

  const auto written = report::write_report(results(), html_at(out.path("r.html")));
  EXPECT_EQ(chromium_console(written.html, out.path("r.png")), "");
  ASSERT_TRUE(fs::exists(out.path("r.png")));
  EXPECT_GT(fs::file_size(out.path("r.png")), 10000u);  // a page was drawn
}

// The page as a reviewer prints it: more than one page, the section titles
// in its text, and the collapsed paired comparisons opened.
TEST_F(Report, PrintsToAPdfWithEverySection) {
  const TempDir out;
  report::ReportOptions options = html_at(out.path("r.html"));
  options.pdf = out.path("r.pdf");
  const auto written = report::write_report(results(), options);
  ASSERT_EQ(written.pdf, options.pdf);
  ASSERT_EQ(std::system(("pdfinfo " + out.path("r.pdf") + " >" + out.path("info.txt")).c_str()), 0);
  const std::string info = slurp(out.path("info.txt"));
  const auto pages = std::stoi(info.substr(info.find("Pages:") + 6));
  EXPECT_GE(pages, 5) << info;
  ASSERT_EQ(
      std::system(("pdftotext -layout " + out.path("r.pdf") + " " + out.path("r.txt")).c_str()), 0);
  const std::string text = slurp(out.path("r.txt"));
  for (const char* title :
       {"Verdict", "Accuracy against compute, and the verdicts", "Campaign",
        "Robustness across plant draws and seeds", "Closed loop", "Timing", "Open loop", "Failures",
        "Configuration", "told apart"}) {  // inside the collapsed paired comparisons
    EXPECT_TRUE(has(text, title)) << title;
  }
}

// The small campaign with one more experiment, run into `dir` and reported
// into `out`.
report::ReportOutcome report_with_experiment(const TempDir& dir, const TempDir& out,
                                             const std::string& experiment) {
  run_campaign(
      load_campaign(dir.write("c.yaml", small_campaign_with(dir.path("results"), experiment))),
      RunOptions{});
  return report::write_report(dir.path("results"), html_at(out.path("r.html")));
}

// A campaign with plant draws: the robustness section has its box plot and
// tables, and the verdict over the random plants is apart from the nominal
// one, computed on the 3 draws x 2 seeds (one row, not one per draw).
TEST(ReportRobustness, DrawsGiveBoxPlotsTablesAndOneRecommendationRow) {
  const TempDir dir, out;
  const auto written = report_with_experiment(
      dir, out,
      "  - name: mc\n    scenarios: [velocity_constant]\n    controllers: [newton]\n"
      "    draws: 3\n");
  const std::string markdown = slurp(written.markdown);
  for (const char* expected :
       {"## Robustness across plant draws and seeds", "### mc / velocity_constant",
        "robustness_0.svg", "| newton | 6 | 3 | 2 |", "| a | b | pairs (same draw and seed) |",
        "| configuration | worst draw | seed |", "Spearman rho of the error",
        "Over the random plants: computed on 6 shared runs (3 random plants, 2 sensor seeds)",
        "On the nominal plant: computed on 2 shared runs (the nominal plant, 2 sensor seeds)",
        "velocity_constant, random plants, 6 shared runs: by closed-loop cost (margin 5 % of the "
        "best): newton ("}) {
    EXPECT_TRUE(has(markdown, expected)) << expected;
  }
  // The recommendation's rows name configurations, never a single draw.
  const std::string recommendation =
      markdown.substr(markdown.find("## Accuracy against compute, and the verdicts"),
                      markdown.find("## Robustness") -
                          markdown.find("## Accuracy against compute, and the verdicts"));
  EXPECT_FALSE(has(recommendation, "draw=")) << recommendation;
  // The small campaign's eight, its two suboptimality figures and mc's box plot.
  EXPECT_EQ(written.figures, 11);
}

// The page's document width in headless Chromium at `window_px`.
int page_width(const fs::path& page, int window_px) {
  const fs::path probe = page.string() + ".width.html";
  std::ofstream(probe) << slurp(page)
                       << "<script>document.title = "
                          "String(document.documentElement.scrollWidth);</script>\n";
  const std::string dom = probe.string() + ".dom";
  const std::string command =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --window-size=" +
      std::to_string(window_px) + ",900 --dump-dom file://" + fs::absolute(probe).string() + " >" +
      dom + " 2>/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
  const std::string text = slurp(dom);
  const auto begin = text.find("<title>") + 7;
  return std::stoi(text.substr(begin, text.find("</title>", begin) - begin));
}

// Twenty parameter sets: no element wider than a 1400 px window, no raw JSON
// in the figures, the key of the accuracy figure numbered in its table.
// Two formulations solved to the optimum on torque_short (projected_newton
// with and without an input-rate weight), and the paper's cold sweeps: one
// table judges both formulations by the same closed-loop cost. Two seeds
// are fewer than three, so no formulation finding is claimed.
TEST(ReportFormulations, OneTableJudgesBothFormulationsAndTwoSeedsClaimNothing) {
  const TempDir dir, out;
  const auto written = report_with_experiment(
      dir, out,
      "  - name: rate\n    scenarios: [torque_short]\n    controllers: [newton]\n"
      "    sweep: {cost.weights.w_du_M: [1e7]}\n");
  const std::string markdown = slurp(written.markdown);
  const std::size_t begin = markdown.find("### torque_short");
  ASSERT_NE(begin, std::string::npos);
  const std::string torque = markdown.substr(begin, markdown.find("\n## ", begin) - begin);
  for (const char* row : {"| newton |", "| newton [cost.weights.w_du_M=1e7] |", "| paper |"}) {
    EXPECT_TRUE(has(torque, row)) << row << "\n" << torque;
  }
  EXPECT_TRUE(has(torque, "no statistical claim is made")) << torque;
  EXPECT_FALSE(has(torque, "property of the formulation")) << torque;
  EXPECT_TRUE(fs::exists(out.path("r_files/trade_off_verdict-1.svg")));
}

TEST(ReportLayout, TwentyParameterSetsFitTheWindow) {
  std::string sets;
  for (int k = 0; k < 20; ++k) {
    sets += "        - {set: rostock_like, C_H: " + std::to_string(1.0 + 0.05 * k) +
            "e-12, J_V: " + std::to_string(0.15 + 0.01 * k) + "}\n";
  }
  const TempDir dir, out;
  const auto written = report_with_experiment(
      dir, out,
      "  - name: sets\n    scenarios: [velocity_constant]\n    controllers: [newton]\n"
      "    seeds: [1]\n    sweep:\n      parameter_set:\n" +
          sets);
  EXPECT_LE(page_width(written.html, 1400), 1400);
  const std::string script = slurp(out.path("r_files/accuracy_compute_0.gp"));
  EXPECT_TRUE(has(script, "unset key")) << "24 series: numbered, not keyed";
  EXPECT_FALSE(has(script, "{\"set\"")) << "no raw parameter set in the figure";
}

// Percentages keep their significant digits and never turn into an
// exponent: a rate of 1 read "1e+02 %" in the robustness table.
TEST(ReportFormat, PercentNeverUsesAnExponent) {
  using report::detail::percent;
  EXPECT_EQ(percent(1.0), "100 %");
  EXPECT_EQ(percent(1.164), "116 %");
  EXPECT_EQ(percent(0.284), "28 %");
  EXPECT_EQ(percent(0.00023), "0.023 %");
  EXPECT_EQ(percent(0.3694, 3), "36.9 %");
  EXPECT_EQ(percent(0.0), "0 %");
}

TEST_F(Report, ShortLabelsNameOnlyWhatVaries) {
  const report::ResultsFolder folder = report::read_results_folder(results());
  const std::vector<std::string> labels = report::detail::short_labels(
      folder,
      {R"(newton [discretisation=rk4,parameter_set={"set":"rostock_like","C_H":7.5e-13,"J_V":0.1}])",
       R"(newton [discretisation=rk4,parameter_set={"set":"rostock_like","C_H":3e-12,"J_V":0.4}])",
       "paper [discretisation=rk4]"});
  EXPECT_EQ(labels, (std::vector<std::string>{"newton [C_H x0.5, J_V x0.5]",
                                              "newton [C_H x2, J_V x2]", "paper"}));
}

// A sweep value equal to the default (heun) with the parameter set restated
// repeats the main experiment's run: the recommendation and its figure list
// that configuration once and say so; a sweep value that changes the run
// (rk4) keeps its own row.
TEST(ReportRepeats, AConfigurationThatRepeatsAnotherIsListedOnce) {
  const TempDir dir, out;
  const auto written = report_with_experiment(dir, out, testing_support::kRepeatingExperiment);
  const std::string markdown = slurp(written.markdown);
  const std::size_t begin = markdown.find("### velocity_constant");
  const std::string scenario = markdown.substr(begin, markdown.find("### torque_short") - begin);
  EXPECT_TRUE(has(scenario, "| newton [discretisation=rk4,parameter_set=rostock_like] |"))
      << scenario;
  EXPECT_FALSE(has(scenario, "| newton [discretisation=heun,parameter_set=rostock_like] |"))
      << scenario;
  EXPECT_TRUE(has(scenario,
                  "under the configuration they repeat (the same scenario, controller and seeds "
                  "as resolved, computed again under another experiment or variant): newton "
                  "[discretisation=heun,parameter_set=rostock_like] (as newton)."))
      << scenario;
  const std::string script = slurp(out.path("r_files/accuracy_compute_0.gp"));
  EXPECT_FALSE(has(script, "discretisation=heun")) << script;
  EXPECT_TRUE(has(script, "discretisation=rk4")) << script;
  EXPECT_FALSE(has(markdown.substr(markdown.find("### torque_short")), "(as ")) << "none there";
}

// A run marked lost_reference (here by editing an ok record, as the runner
// would have written it) keeps its configuration from the recommendation,
// and the row and the failures section say why.
TEST_F(Report, ARunThatLostTheReferenceDoesNotMeetTheTargetsAndSaysWhen) {
  const fs::path folder = copy_of_results("lost");
  bool edited = false;
  for (const auto& entry : fs::directory_iterator(folder / "runs")) {
    if (entry.path().extension() != ".json") continue;
    nlohmann::ordered_json run = read_json_file(entry.path());
    const auto& definition = run["definition"];
    if (definition["controller"]["name"] != "newton" ||
        definition["scenario"]["name"] != "torque_short" || definition["seed"] != 2) {
      continue;
    }
    run["status"] = "lost_reference";
    run["message"] = "lost the reference at t = 0.45 s: test";
    run["summary"]["lost_reference_at_s"] = 0.45;
    std::ofstream(entry.path()) << run.dump();
    edited = true;
  }
  ASSERT_TRUE(edited);
  const TempDir out;
  const std::string markdown =
      slurp(report::write_report(folder, html_at(out.path("r.html"))).markdown);
  for (const char* expected :
       {"| 1/2 [0.013, 0.99] | 0 | no |",                    // newton: one run not ok, no chatter
        "  - runs not ok [95 %]: newton 1/2 [0.013, 0.99]",  // first screen
        "| lost_reference | lost the reference at t = 0.45 s: test |"}) {
    EXPECT_TRUE(has(markdown, expected)) << expected;
  }
}

// Every solve time of a run's CSV set to `seconds`, so that the verdict's
// timing comparison is known.
void set_solve_times(const fs::path& csv, double seconds) {
  std::istringstream in(slurp(csv));
  std::string header, line, out;
  std::getline(in, header);
  out = header + "\n";
  std::vector<std::string> names;
  std::stringstream cells(header);
  for (std::string cell; std::getline(cells, cell, ',');) names.push_back(cell);
  const auto column = std::find(names.begin(), names.end(), "solve_time_s") - names.begin();
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) fields.push_back(cell);
    fields.resize(names.size());
    fields[static_cast<std::size_t>(column)] = std::to_string(seconds);
    for (std::size_t k = 0; k < fields.size(); ++k) out += (k ? "," : "") + fields[k];
    out += "\n";
  }
  std::ofstream(csv) << out;
}

// Known numbers written into the runs (docs/results.md, "The verdict"): on
// velocity_constant newton and paper differ by 0.01 rad/s; on torque_short
// paper stays 20 % above the optimum and tracks 0.04 N m better. Two seeds
// are fewer than three: the tables give the intervals, and no
// recommendation and no formulation finding is claimed. The horizon
// variants, one seed each, are not ranked.
TEST_F(Report, RanksKnownNumbersOnSharedRunsAndDrawsTheParetoFront) {
  const fs::path folder = copy_of_results("known");
  struct Known {
    double rms, median_s, p99_s, suboptimality;
  };
  // (scenario, controller, variant, seed) -> numbers
  const std::map<std::tuple<std::string, std::string, std::string, int>, Known> known{
      {{"velocity_constant", "newton", "", 1}, {0.05, 1e-5, 2e-5, 0.0}},
      {{"velocity_constant", "newton", "", 2}, {0.07, 1e-5, 2e-5, 0.0}},  // mean 0.06
      {{"velocity_constant", "newton", "horizon=3", 1}, {0.06, 4e-6, 8e-6, 0.0}},
      {{"velocity_constant", "newton", "horizon=10", 1}, {0.04, 1e-4, 2e-4, 0.0}},
      {{"velocity_constant", "paper", "", 1}, {0.08, 5e-6, 1e-5, 0.1}},
      {{"velocity_constant", "paper", "", 2}, {0.06, 5e-6, 1e-5, 0.1}},  // mean 0.07
      {{"torque_short", "newton", "", 1}, {0.13, 1e-5, 2e-5, 0.0}},
      {{"torque_short", "newton", "", 2}, {0.14, 1e-5, 2e-5, 0.0}},
      {{"torque_short", "paper", "", 1}, {0.09, 5e-6, 1e-5, 0.2}},
      {{"torque_short", "paper", "", 2}, {0.10, 5e-6, 1e-5, 0.2}}};
  int edited = 0;
  for (const auto& entry : fs::directory_iterator(folder / "runs")) {
    if (entry.path().extension() != ".json") continue;
    nlohmann::ordered_json run = read_json_file(entry.path());
    const auto& d = run["definition"];
    const auto it = known.find({d["scenario"]["name"].get<std::string>(),
                                d["controller"]["name"].get<std::string>(),
                                d["variant"].get<std::string>(), d["seed"].get<int>()});
    ASSERT_NE(it, known.end()) << d.dump();
    run["status"] = "ok";
    auto& summary = run["summary"];
    summary["rms_error_settled"] = it->second.rms;
    summary["solve_cpu_time_median_s"] = summary["solve_time_median_s"] = it->second.median_s;
    summary["solve_cpu_time_p99_s"] = summary["solve_time_p99_s"] = it->second.p99_s;
    summary["suboptimality_median"] = it->second.suboptimality;
    summary["deadline_misses"] = 0;
    summary["chatter"] = d["variant"] == "horizon=3" ? 1 : 0;  // drawn in the chatter figure
    std::ofstream(entry.path()) << run.dump();
    set_solve_times(fs::path(entry.path()).replace_extension(".csv"), it->second.median_s);
    ++edited;
  }
  ASSERT_EQ(edited, 10);
  const TempDir out;
  const auto written = report::write_report(folder, html_at(out.path("r.html")));
  const std::string markdown = slurp(written.markdown);
  const auto section = [&](const std::string& from, const std::string& to) {
    const std::size_t begin = markdown.find(from);
    EXPECT_NE(begin, std::string::npos) << from;
    return begin == std::string::npos ? ""
                                      : markdown.substr(begin, markdown.find(to, begin) - begin);
  };
  const std::string velocity = section("### velocity_constant", "### torque_short");
  EXPECT_TRUE(has(velocity, "computed on 2 shared runs (the nominal plant, 2 sensor seeds)"))
      << velocity;
  EXPECT_TRUE(has(velocity, "2 runs, fewer than 3: no statistical claim is made")) << velocity;
  EXPECT_TRUE(has(velocity, "by tracking: no claim on 2 runs (lowest: newton).")) << velocity;
  // paper 0.08, 0.06: t(1) = 12.706 times s / sqrt(2) = 0.01, 0.07 -+ 0.127; the paired
  // differences +0.03, -0.01: s / sqrt(2) = 0.02, 0.01 -+ 0.254.
  EXPECT_TRUE(has(velocity, "| 0.07 [-0.0571, 0.197] rad/s | 0.01 [-0.244, 0.264], undetermined"))
      << velocity;
  EXPECT_TRUE(has(velocity, "newton [horizon=3] (1); newton [horizon=10] (1).")) << velocity;
  EXPECT_FALSE(has(velocity, "Recommended")) << "no claim on two runs";

  const std::string torque = section("### torque_short", "## Robustness");
  EXPECT_FALSE(has(torque, "property of the formulation")) << "no claim on two runs";
  EXPECT_TRUE(has(section("## Verdict", "## Campaign"),
                  "torque_short, 2 shared runs: by closed-loop cost: no claim on 2 runs"));

  // The front: horizon=3 (fastest) and horizon=10 (most accurate); newton is
  // slower than horizon=3 and no more accurate, paper slower and less accurate.
  for (const char* row :
       {"| newton [horizon=3] | warm_start | 500 | 0.06 | 4 us | 8 us | 1 | yes |",
        "| newton [horizon=10] | warm_start | 500 | 0.04 | 100 us | 200 us | 1 | yes |",
        "| newton | warm_start | 500 | 0.06 | 10 us | 20 us | 2 |  |"}) {
    EXPECT_TRUE(has(velocity, row)) << row << "\n" << velocity;
  }
  EXPECT_TRUE(fs::exists(out.path("r_files/accuracy_compute_0.svg")));
  EXPECT_TRUE(fs::exists(out.path("r_files/suboptimality_verdict-0.svg")));
  const std::string script = slurp(out.path("r_files/accuracy_compute_0.gp"));
  EXPECT_TRUE(has(script, "Pareto front"));
  EXPECT_TRUE(has(script, "with xerrorbars")) << "the p99 bar";
  const std::string chatter = slurp(out.path("r_files/chatter.gp"));
  EXPECT_TRUE(has(chatter, "velocity_constant / newton [horizon=3] seed 1")) << chatter;
  EXPECT_EQ(count(chatter, "set title"), 1u) << "only the run flagged";
}

TEST_F(Report, SaysWhatIsMissingAndRefusesANewerSchema) {
  const fs::path folder = copy_of_results("partial");
  // A run's trajectory is lost, the open-loop summary too, and the run was interrupted.
  const fs::path csv =
      *std::find_if(fs::directory_iterator(folder / "runs"), fs::directory_iterator{},
                    [](const auto& e) { return e.path().extension() == ".csv"; });
  fs::remove(csv);
  fs::remove(folder / "open_loop_summary.csv");
  nlohmann::ordered_json manifest = read_json_file(folder / "manifest.json");
  manifest["status"] = "interrupted";
  std::ofstream(folder / "manifest.json") << manifest.dump();
  const TempDir out;
  const std::string html = slurp(report::write_report(folder, html_at(out.path("r.html"))).html);
  EXPECT_TRUE(has(html, "has no trajectory file")) << "has no trajectory file";
  EXPECT_TRUE(has(html, "open_loop_summary.csv is missing")) << "open_loop_summary.csv is missing";
  EXPECT_TRUE(has(html, "did not finish")) << "did not finish";

  // A damaged trajectory, a partial merge across builds, an open-loop file
  // and an embedded target's summary of the wrong shape.
  const fs::path other_csv =
      *std::find_if(fs::directory_iterator(folder / "runs"), fs::directory_iterator{},
                    [](const auto& e) { return e.path().extension() == ".csv"; });
  std::ofstream(other_csv, std::ios::app) << "1,2,3\n";
  // A run's summary with a field mistyped and one missing.
  const fs::path run_file = fs::path(other_csv).replace_extension(".json");
  nlohmann::ordered_json run = read_json_file(run_file);
  run["summary"]["deadline_misses"] = "none";
  run["summary"].erase("closed_loop_cost");
  std::ofstream(run_file) << run.dump();
  manifest["status"] = "partial";
  manifest["missing_shards"] = {2};
  manifest["unfinished_shards"] = nlohmann::ordered_json::array();
  manifest["mixed_builds"] = true;
  std::ofstream(folder / "manifest.json") << manifest.dump();
  const fs::path open_loop = *fs::directory_iterator(folder / "open_loop");
  std::ofstream(open_loop.parent_path() / "ol-000000000000.json") << "[\"not a record\"]";
  fs::create_directories(folder / "embedded");
  std::ofstream(folder / "embedded" / "cortex-m4f.json") << "{\"target\": \"cortex-m4f\"}";
  const std::string damaged =
      slurp(report::write_report(folder, html_at(out.path("damaged.html"))).html);
  EXPECT_TRUE(has(
      damaged, "has 3 fields, the header " +
                   std::to_string(hst::record::field_names<hst::record::TrajectoryRow>().size())))
      << "the damaged row is named";
  EXPECT_TRUE(has(damaged,
                  "summary.deadline_misses is not an integer, "
                  "summary.closed_loop_cost is missing"))
      << "a damaged summary";
  EXPECT_TRUE(has(damaged, "A partial merge: shards [2] are missing")) << "partial";
  EXPECT_TRUE(has(damaged, "more than one build of hstbench")) << "mixed builds";
  EXPECT_TRUE(has(damaged, "ol-000000000000.json is not a JSON object")) << "wrong shape";
  EXPECT_TRUE(has(damaged, "cortex-m4f.json: not a target run")) << "an embedded summary";

  // A target's summary as the writer wrote it before its fields were
  // defined once (no solver storage), and one with a mistyped clock: the
  // figures they lack read n/a and the notes name each field; the report
  // goes into a folder that does not exist yet.
  std::ofstream(folder / "embedded" / "cortex-m4f.json")
      << R"({"target": "cortex-m4f", "clock_hz": "fast", "configurations": [],
             "memory": {"flash_bytes": 1, "static_ram_bytes": 2, "heap_bytes": 3,
                        "peak_stack_bytes": 4, "sbrk_calls_after_setup": 0}})";
  const std::string old_target =
      slurp(report::write_report(folder, html_at(out.path("new/folder/r.html"))).html);
  EXPECT_TRUE(has(old_target, "clock_hz is not a number")) << "a mistyped field";
  EXPECT_TRUE(has(old_target, "memory.solver_storage_bytes is missing")) << "a missing field";
  fs::remove_all(folder / "runs");  // no figures either, that would make the folder
  fs::remove_all(folder / "open_loop");
  EXPECT_TRUE(fs::exists(report::write_report(folder, html_at(out.path("runless/r.html"))).html));

  manifest["schema_version"] = schema::kVersion + 1;
  std::ofstream(folder / "manifest.json") << manifest.dump();
  try {
    report::write_report(folder, html_at(out.path("r2.html")));
    ADD_FAILURE() << "a newer schema was rendered";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("schema version " + std::to_string(schema::kVersion + 1) + ", newer"));
  }
  EXPECT_THROW(report::write_report(out.path("nowhere"), html_at(out.path("r3.html"))),
               std::runtime_error);
}

}  // namespace
}  // namespace hst
