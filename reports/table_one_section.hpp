// The Table I section: the prediction model's discretisation beside the
// paper's Table I (intervals over seeds, the ratios to Euler-Heun), the
// stiffness study (the same ratios against omega_n Ts) and the damping
// map (over omega_n Ts and zeta). Internal to reports/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// A scenario's velocity runs of one controller over several rigs: the mean
// errors and ratios per omega_n Ts.
struct StiffnessStudy {
  std::string title;
  std::vector<double> omega_Ts, euler, heun, rk4, euler_ratio, rk4_ratio;
  Rows rows;
  std::string crossing;  // where the Euler / Heun ratio crosses the paper's
  int not_ok = 0;
};

// One cell of the map over omega_n Ts and zeta: Table I's ratios there.
struct MapCell {
  double omega_Ts, zeta, euler_ratio, rk4_ratio, heun_rms;
};

// The ratios over omega_n Ts and zeta, and the cell closest to the paper's
// pair of ratios among those where Euler-Heun tracks.
struct DampingMap {
  std::string title;
  int index = 0;  // of the figure
  std::vector<MapCell> cells;
  Rows rows;
  std::optional<MapCell> closest;
};

struct TableOneView {
  Rows table;  // the paper's row first; empty without a Table I experiment
  std::vector<StiffnessStudy> stiffness;
  std::vector<DampingMap> maps;
};

TableOneView collect_table_one(const ResultsFolder& results);
void plot_stiffness(Context& c, const StiffnessStudy& study, int index);
void plot_damping_map(Context& c, const DampingMap& map);
void write_table_one(Context& c, const TableOneView& view);

}  // namespace hst::report::detail
