// What the files that write the report's sections share: the context a
// section writes into (the page of document.hpp, the verdicts), figures,
// labels, file output and the sections themselves; formatting, run fields
// and plot styles come with it (format.hpp, run_fields.hpp, gnuplot.hpp).
// Internal to reports/.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "reports/document.hpp"
#include "reports/format.hpp"
#include "reports/gnuplot.hpp"
#include "reports/report.hpp"
#include "reports/results_folder.hpp"
#include "reports/run_fields.hpp"
#include "results/verdict.hpp"

namespace hst::report::detail {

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

// The variant label without `field=...` (commas inside a list or mapping value kept).
std::string without_field(const std::string& variant, const std::string& field);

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

}  // namespace hst::report::detail
