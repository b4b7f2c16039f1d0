// The report's building blocks, shared by the files that write its
// sections: the page (HTML with its Markdown twin), the context a section
// writes into, number formatting, what a run record says, and the plot
// styles. Internal to reports/.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "reports/report.hpp"
#include "reports/results_folder.hpp"

namespace hst::report::detail {

using Rows = std::vector<std::vector<std::string>>;

std::string escape(const std::string& text);
std::string fmt(double value, int digits = 3);
std::string fmt_time(double seconds);            // in us, ms or s
double number(const Json& value);                // NaN unless a number
double mean(const std::vector<double>& values);  // of the finite values; NaN if none

// The page and its Markdown twin, written side by side.
class Document {
 public:
  void section(const std::string& id, const std::string& title) {
    html_ += "<h2 id=\"" + id + "\">" + escape(title) + "</h2>\n";
    md_ += "\n## " + title + "\n\n";
  }
  void subsection(const std::string& title) {
    html_ += "<h3>" + escape(title) + "</h3>\n";
    md_ += "\n### " + title + "\n\n";
  }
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

struct Context {
  const ResultsFolder& results;
  const ReportOptions& options;
  std::filesystem::path figure_folder;
  std::string figure_link;  // the folder as the Markdown links it
  Document doc;
};

void add_figure(Context& c, const std::string& name, const std::string& script, int width,
                int height, const std::string& caption);

double summary_number(const ClosedLoopRecord& run, const char* key);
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

// The sections written outside report.cpp.
void recommendation(Context& c);       // recommendation.cpp: accuracy against compute, ranking
void closed_loop_figures(Context& c);  // closed_loop_section.cpp
void timing(Context& c);               // closed_loop_section.cpp
void table_one(Context& c);            // table_one.cpp: Table I and the stiffness study

}  // namespace hst::report::detail
