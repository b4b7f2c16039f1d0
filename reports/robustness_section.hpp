// The robustness section: per experiment and scenario, each configuration
// over its plant draws and seeds (results/robustness.hpp computes the
// statistics; this shows them). Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// What one experiment and scenario shows.
struct RobustnessGroup {
  std::string experiment, scenario;
  std::string unit;     // of the error
  bool torque = false;  // the error is a torque's
  // Per configuration, numbered as its box: the error's statistics and the
  // rates of runs not ok and of deadline misses, with their intervals.
  Rows table;
  // The boxes: the runs' errors of each configuration with a finite one,
  // and the number of its table row.
  std::vector<std::vector<double>> boxes;
  std::vector<std::string> box_numbers;
  Rows pairs;        // paired comparisons on the same draws and seeds
  Rows worst;        // the worst run of each configuration
  Rows sensitivity;  // Spearman's rho per parameter, strongest first
};

// Empty where no experiment repeats a configuration over draws or seeds.
std::vector<RobustnessGroup> collect_robustness(const ResultsFolder& results);
// The box plot of group `index`, where it has any box.
void plot_robustness(Context& c, const RobustnessGroup& group, int index);
void write_robustness(Context& c, const std::vector<RobustnessGroup>& groups);

}  // namespace hst::report::detail
