#include "reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "reports/campaign_section.hpp"
#include "reports/closed_loop_section.hpp"
#include "reports/configuration_section.hpp"
#include "reports/embedded_section.hpp"
#include "reports/failures_section.hpp"
#include "reports/gnuplot.hpp"
#include "reports/open_loop_section.hpp"
#include "reports/precision_section.hpp"
#include "reports/recommendation_section.hpp"
#include "reports/report_page.hpp"
#include "reports/robustness_section.hpp"
#include "reports/table_one_section.hpp"
#include "reports/target_loop_section.hpp"
#include "reports/timing_section.hpp"
#include "reports/verdict_section.hpp"
#include "results/schema.hpp"

namespace hst::report {
namespace {

using namespace detail;
namespace fs = std::filesystem;

const char* kStyle =
    R"(body { font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1160px; color: #222; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; display: block; max-width: 100%; overflow-x: auto; }
td { overflow-wrap: break-word; }
p, li { overflow-wrap: break-word; }
details { margin: 0.5em 0 1.5em; }
@media print { table { display: table; font-size: 0.7em; } body { max-width: none; } }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; }
figure { margin: 1em 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.8em; }
.note { background: #fff8dc; padding: 0.5em 1em; border-left: 4px solid #e0b000; }
nav a { margin-right: 1em; })";

}  // namespace

namespace detail {

void write_text_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace detail

namespace {

// The page's sections in order: each one's anchor, heading, navigation
// link and writer. The navigation bar and the PDF's outline follow it.
struct Section {
  const char *id, *title, *link;
  void (*write)(Context&);
};
constexpr Section kSections[] = {
    {"verdict", "Verdict", "Verdict", write_first_screen},
    {"header", "Campaign", "Campaign",
     [](Context& c) { write_campaign(c, collect_campaign(c.results)); }},
    {"recommendation", "Accuracy against compute, and the verdicts", "Accuracy and verdicts",
     write_recommendation},
    {"robustness", "Robustness across plant draws and seeds", "Robustness",
     [](Context& c) { write_robustness(c, collect_robustness(c.results)); }},
    {"closed-loop", "Closed loop", "Closed loop",
     [](Context& c) { write_closed_loop(c, collect_closed_loop(c.results)); }},
    {"timing", "Timing", "Timing", [](Context& c) { write_timing(c, collect_timing(c.results)); }},
    {"open-loop", "Open loop", "Open loop",
     [](Context& c) { write_open_loop(c, collect_open_loop(c.results)); }},
    {"table-i", "Table I: discretisation of the prediction model", "Table I",
     [](Context& c) { write_table_one(c, collect_table_one(c.results)); }},
    {"precision", "Single against double precision", "Precision",
     [](Context& c) { write_precision(c, collect_precision(c.results)); }},
    {"embedded", "Embedded targets", "Embedded",
     [](Context& c) {
       write_embedded(c, collect_embedded(c.results));
       write_target_loops(c, collect_target_loops(c.results));
     }},
    {"failures", "Failures", "Failures",
     [](Context& c) { write_failures(c, collect_failures(c.results)); }},
    {"configuration", "Configuration", "Configuration",
     [](Context& c) { write_configuration(c, collect_configuration(c.results)); }},
};

}  // namespace

ReportOutcome write_report(const fs::path& results, const ReportOptions& options) {
  if (options.html.empty()) throw std::runtime_error("no HTML file named");
  if (fs::is_directory(options.html)) {
    throw std::runtime_error(options.html.string() + ": is a folder; name the HTML file");
  }
  for (const double target : {options.velocity_target, options.torque_target}) {
    if (!(target > 0.0 && std::isfinite(target))) {
      throw std::runtime_error("the accuracy targets must be positive and finite");
    }
  }
  const ResultsFolder folder = read_results_folder(results);
  std::error_code error;  // the folder of the page: the command checked it can be made
  fs::create_directories(fs::absolute(options.html).parent_path(), error);
  if (error) throw std::runtime_error("cannot make the folder of " + options.html.string());
  ReportOutcome outcome;
  outcome.html = options.html;
  outcome.markdown = fs::path(options.html).replace_extension(".md");
  const std::string stem = fs::path(options.html).stem().string();
  Context c{folder,
            options,
            fs::absolute(options.html).parent_path() / (stem + "_files"),
            stem + "_files",
            {}};
  c.verdicts = collect_verdicts(c.results, c.options);
  for (const Section& section : kSections) {
    c.doc.section(section.id, section.title);
    section.write(c);
  }

  const std::string title =
      "hstbench report: " + json_text(at(folder.manifest, schema::key::kCampaign));
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      escape(title) + "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n<h1>" +
      escape(title) + "</h1>\n<nav>";
  for (const Section& section : kSections) {
    html += "<a href=\"#" + std::string(section.id) + "\">" + section.link + "</a>";
  }
  html += "</nav>\n" + c.doc.html() + "</body>\n</html>\n";
  write_text_file(outcome.html, html);
  write_text_file(outcome.markdown, "# " + title + "\n" + c.doc.markdown());
  outcome.figures = c.doc.figures();
  if (!options.pdf.empty()) {
    print_pdf(outcome.html, c.figure_folder / "print.html", options.pdf);
    outcome.pdf = options.pdf;
  }
  return outcome;
}

}  // namespace hst::report
