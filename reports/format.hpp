// How the report writes numbers and text: escaping, significant digits,
// times, means, lists and intervals. Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/results_folder.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {

std::string escape(const std::string& text);
std::string fmt(double value, int digits = 3);
std::string fmt_time(double seconds);  // in us, ms or s
// A fraction as "28 %": `digits` significant, never an exponent ("116 %").
std::string percent(double fraction, int digits = 2);
double number(const Json& value);                // NaN unless a number
double mean(const std::vector<double>& values);  // of the finite values; NaN if none
std::string join(const std::vector<std::string>& items, const std::string& separator);
// "mean [low, high]", the mean alone without an interval, "" without a mean.
std::string with_interval(const stats::Interval& i, bool time = false);

}  // namespace hst::report::detail
