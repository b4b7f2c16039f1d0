// The closed-loop section: a figure per scenario like the paper's
// Figs. 8-17, every run's numbers, the chatter figure and where eq. 18 is
// positive. Internal to reports/.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// One run's series in its scenario's figure.
struct TrajectorySeries {
  std::string label;  // in the key: only what varies between the figure's runs
  std::string full_label;
  std::vector<double> time, reference, output, error, alpha_M, alpha_P, u_M, u_P;
  std::vector<double> criterion_magnitude, criterion_positive;  // |S| where S != 0; S where S > 0
  std::vector<double> pump_speed, load_torque, pressure_bar;
  double settled_error = 0.0;  // the largest |error| after settling
};

struct ScenarioFigure {
  std::string scenario;
  bool torque = false;
  bool varying_disturbances = false;  // pump speed or load torque change
  double lower_u_M = 0.0;             // eps_M, the lower bound of u_M
  double error_range = 0.0;           // the error panel's: all but the worst series after settling
  std::vector<TrajectorySeries> series;
  std::string hidden, clipped;  // notes: series hidden under others, and left the error panel
};

// A chattering configuration: both inputs over 3 s from just before its
// longest alternation.
struct ChatterPanel {
  std::string title;
  std::vector<double> time, u_M, u_P;
};

struct ClosedLoopView {
  std::vector<ScenarioFigure> figures;
  Rows runs;  // the numbers behind the figures, every run
  std::vector<ChatterPanel> chatter;
  std::string chatter_alike;  // configurations that chatter step for step as a shown one
  Rows criterion_locations;   // where S > 0: holds, ramps, near a range change
};

ClosedLoopView collect_closed_loop(const ResultsFolder& results);
void plot_closed_loop(Context& c, const ScenarioFigure& figure, int index);
void plot_chatter(Context& c, const ClosedLoopView& view);
void write_closed_loop(Context& c, const ClosedLoopView& view);

}  // namespace hst::report::detail
