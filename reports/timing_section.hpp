// The timing section: the distribution of the solve time per closed-loop
// step, per controller (sweep variants left out), against the deadlines.
// Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// A controller's distribution: at most about 1500 points of its CDF.
struct TimeDistribution {
  std::string controller;
  std::vector<double> time, fraction;
};

struct TimingView {
  std::vector<TimeDistribution> distributions;
  Rows rows;                      // steps, median, p99 and max of the wall time
  std::vector<double> deadlines;  // the budgets' wall times, else the sampling times
};

TimingView collect_timing(const ResultsFolder& results);
void plot_timing(Context& c, const TimingView& view);
void write_timing(Context& c, const TimingView& view);

}  // namespace hst::report::detail
