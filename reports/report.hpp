// `hstbench report`: one self-contained HTML page (figures inlined as SVG,
// made by gnuplot) and a Markdown summary, from a results folder alone. The
// sections follow a design review: recommendation first, then the figures,
// then the tables, failures and the configuration.
#pragma once

#include <filesystem>
#include <string>

namespace hst::report {

struct ReportOptions {
  std::filesystem::path html = "report.html";  // report.md and report_files/ go beside it
  // The accuracy target of the recommendation: RMS tracking error after
  // settling, per objective (rad/s and N m).
  double velocity_target = 0.5;
  double torque_target = 0.5;
  std::filesystem::path pdf;  // when set, the page is also printed there (headless Chromium)
};

struct ReportOutcome {
  std::filesystem::path html, markdown, pdf;  // pdf empty unless asked for
  int figures = 0;
};

// Throws std::runtime_error for a folder it cannot read (no manifest, a
// newer schema), when gnuplot fails or when Chromium cannot print the PDF.
ReportOutcome write_report(const std::filesystem::path& results, const ReportOptions& options);

}  // namespace hst::report
