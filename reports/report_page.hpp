// The report's building blocks, shared by the files that write its
// sections: the page (HTML with its Markdown twin), the context a section
// writes into, number formatting, what a run record says, and the plot
// styles. Internal to reports/.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "reports/report.hpp"
#include "reports/results_folder.hpp"
#include "results/verdict.hpp"

namespace hst::report::detail {

using Rows = std::vector<std::vector<std::string>>;

std::string escape(const std::string& text);
std::string fmt(double value, int digits = 3);
std::string fmt_time(double seconds);            // in us, ms or s
double number(const Json& value);                // NaN unless a number
double mean(const std::vector<double>& values);  // of the finite values; NaN if none
std::string join(const std::vector<std::string>& items, const std::string& separator);
// "mean [low, high]", the mean alone without an interval, "" without a mean.
std::string with_interval(const stats::Interval& i, bool time = false);

// The page and its Markdown twin, written side by side.
class Document {
 public:
  void section(const std::string& id, const std::string& title) {
    html_ += "<h2 id=\"" + id + "\">" + escape(title) + "</h2>\n";
    md_ += "\n## " + title + "\n\n";
  }
  void subsection(const std::string& title, const std::string& id = "") {
    html_ += (id.empty() ? "<h3>" : "<h3 id=\"" + id + "\">") + escape(title) + "</h3>\n";
    md_ += "\n### " + title + "\n\n";
  }
  // Lines that each link to a section of the page; a nested line sits
  // under the line before it.
  struct LinkedLine {
    std::string text, id;
    bool nested = false;
  };
  void linked_list(const std::vector<LinkedLine>& lines) {
    html_ += "<ul>\n";
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const LinkedLine& line = lines[i];
      if (line.nested && (i == 0 || !lines[i - 1].nested)) html_ += "<ul>\n";
      html_ += "<li><a href=\"#" + line.id + "\">" + escape(line.text) + "</a></li>\n";
      if (line.nested && (i + 1 == lines.size() || !lines[i + 1].nested)) html_ += "</ul>\n";
      md_ += (line.nested ? "  - " : "- ") + line.text + "\n";
    }
    html_ += "</ul>\n";
    md_ += "\n";
  }
  // A part collapsed in the page (open in Markdown).
  void begin_details(const std::string& summary) {
    html_ += "<details><summary>" + escape(summary) + "</summary>\n";
  }
  void end_details() { html_ += "</details>\n"; }
  void paragraph(const std::string& text) {
    html_ += "<p>" + escape(text) + "</p>\n";
    md_ += text + "\n\n";
  }
  void table(const std::vector<std::string>& header, const Rows& rows) {
    html_ += "<table>\n<thead><tr>";
    for (const std::string& h : header) html_ += "<th>" + escape(h) + "</th>";
    html_ += "</tr></thead>\n<tbody>\n";
    md_ += "|";
    for (const std::string& h : header) md_ += " " + h + " |";
    md_ += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md_ += "---|";
    md_ += "\n";
    for (const auto& row : rows) {
      html_ += "<tr>";
      md_ += "|";
      for (const std::string& cell : row) {
        html_ += "<td>" + escape(cell) + "</td>";
        std::string flat = cell;
        std::replace(flat.begin(), flat.end(), '|', '/');
        std::replace(flat.begin(), flat.end(), '\n', ' ');
        md_ += " " + flat + " |";
      }
      html_ += "</tr>\n";
      md_ += "\n";
    }
    html_ += "</tbody>\n</table>\n";
    md_ += "\n";
  }
  void figure(const std::string& svg, const std::string& file, const std::string& caption) {
    html_ += "<figure>" + svg + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
    md_ += "![" + caption + "](" + file + ")\n\n";
    ++figures_;
  }
  void preformatted(const std::string& text) {
    html_ += "<pre>" + escape(text) + "</pre>\n";
    md_ += "```\n" + text + "\n```\n\n";
  }
  void note(const std::string& text) {
    html_ += "<p class=\"note\">" + escape(text) + "</p>\n";
    md_ += "> " + text + "\n\n";
  }
  const std::string& html() const { return html_; }
  const std::string& markdown() const { return md_; }
  int figures() const { return figures_; }

 private:
  std::string html_, md_;
  int figures_ = 0;
};

// One scenario's verdicts (verdict_section.cpp): on the nominal plant, and
// over the random plant draws (empty without draws).
struct ScenarioVerdict {
  std::string scenario, unit, anchor;
  verdict::Verdict nominal, robust;
  std::map<std::string, std::string> same_as;  // repeated_configurations
};

struct Context {
  const ResultsFolder& results;
  const ReportOptions& options;
  std::filesystem::path figure_folder;
  std::string figure_link;  // the folder as the Markdown links it
  Document doc;
  std::vector<ScenarioVerdict> verdicts{};
};

void add_figure(Context& c, const std::string& name, const std::string& script, int width,
                int height, const std::string& caption);

double summary_number(const ClosedLoopRecord& run, const char* key);
// The summary's CPU-time figure `cpu`; its wall-time `wall` for a folder
// written before CPU times were recorded.
double solve_cpu_time(const ClosedLoopRecord& run, const char* cpu, const char* wall);
std::string summary_text(const ClosedLoopRecord& run, const char* key);
// A number of the run's resolved block (NaN for a run file without one).
double resolved_number(const ClosedLoopRecord& run, const char* key, std::size_t index = 0);
// The scenario's settling time as the run's definition has it (0 if none).
double resolved_settling(const ClosedLoopRecord& run);
// The scenarios in the campaign's order.
std::vector<std::string> scenarios_of(const ResultsFolder& r);
// The tracked output's unit in a run or a scenario: rad/s, or N m for torque.
std::string unit_of(const ClosedLoopRecord& run);
std::string unit_of(const ResultsFolder& r, const std::string& scenario);
// The variant label without `field=...` (commas inside a list or mapping value kept).
std::string without_field(const std::string& variant, const std::string& field);

// A key entry shown as written, also where enhanced text is on.
std::string title(const std::string& text);
// Series k's colour (16 distinct), and its colour with a dash pattern.
std::string series_colour(std::size_t k);
std::string series_style(std::size_t k);
std::string plot_list(const std::vector<std::string>& items);

// The configurations of `scenario` whose every run repeats a run of one
// earlier configuration, each mapped to the one it repeats.
std::map<std::string, std::string> repeated_configurations(const ResultsFolder& results,
                                                           const std::string& scenario);
// A short label per series: the fields of `controller [a=1,b=2]` that are
// the same in every label are left out, and a parameter set reads as the
// ratios of the values it changes to its base set's (`C_H x0.5`).
std::vector<std::string> short_labels(const ResultsFolder& results,
                                      const std::vector<std::string>& labels);

// Throws std::runtime_error when the file cannot be written whole.
void write_text_file(const std::filesystem::path& file, const std::string& text);
// `html` printed to `pdf` by headless Chromium, from `print_copy` (the page
// with its collapsed parts open). Throws std::runtime_error with
// Chromium's output when it fails.
void print_pdf(const std::filesystem::path& html, const std::filesystem::path& print_copy,
               const std::filesystem::path& pdf);

// The sections written outside report.cpp.
std::vector<ScenarioVerdict> verdicts_of(const Context& c);  // verdict_section.cpp
const char* criterion_key(verdict::Criterion k);    // as in the campaign's `verdict:` block
const char* criterion_title(verdict::Criterion k);  // as the page names it
void first_screen(Context& c);  // verdict_section.cpp: the summary that opens the page
void verdict_tables(Context& c, const ScenarioVerdict& v);  // verdict_section.cpp
void recommendation(Context& c);       // recommendation.cpp: accuracy against compute, verdicts
void closed_loop_figures(Context& c);  // closed_loop_section.cpp
void timing(Context& c);               // closed_loop_section.cpp
void table_one(Context& c);            // table_one.cpp: Table I and the stiffness study

}  // namespace hst::report::detail
