// The section "Accuracy against compute, and the verdicts": per scenario,
// the accuracy figure (each configuration's RMS error against its median
// solve time, curves through iteration budgets, the Pareto front) and its
// table, then the verdict tables (verdict_section.cpp). Internal to reports/.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// One configuration of the figure: its runs' mean RMS error after settling
// and the median over runs of their median and p99 solve CPU times.
struct ComputePoint {
  std::string configuration, start, limit;
  double rms = 0.0, median = 0.0, p99 = 0.0;
  int runs = 0;
  bool pareto = false;
};

struct AccuracyView {
  std::string scenario, unit;
  // One curve per solver family (the controller, other sweep fields kept
  // apart) through its iteration budgets, by median time.
  std::vector<std::vector<ComputePoint>> curves;
  std::vector<std::string> labels;  // the curves' short labels
  std::vector<double> front_time, front_rms;
  Rows rows;  // every point, numbered by its curve
};

// Plant draws are left out, and so are the configurations in `same_as`
// (repeated_configurations). No curves where no run has a summary.
AccuracyView collect_accuracy(const ResultsFolder& results, const std::string& scenario,
                              const std::map<std::string, std::string>& same_as);
void plot_accuracy(Context& c, const AccuracyView& view, int figure);
void write_recommendation(Context& c);

}  // namespace hst::report::detail
