// The open-loop section: every solver configuration on every instance of
// each problem set, cold and warm: success rates and times per tolerance
// profile, verified claims of convergence, and Dolan-More performance
// profiles. Internal to reports/.
#pragma once

#include <string>
#include <vector>

#include "reports/report_page.hpp"

namespace hst::report::detail {

// One controller's performance profile: the fraction of instances solved
// within tau times the best time, a step at each solved instance.
struct ProfileCurve {
  std::string controller;
  std::vector<double> tau, fraction;
  bool solved_none = false;
};

// A problem set and start, one panel of the figure.
struct ProfilePanel {
  std::string title;
  std::vector<ProfileCurve> curves;
};

struct OpenLoopView {
  bool has_problem_sets = false;
  Rows success, speed;  // per set, start and controller: each tolerance profile
  Rows claims;          // claims of convergence and the check's verdict
  std::vector<ProfilePanel> panels;
  double tau_max = 2.0;  // one x-range for every panel
};

OpenLoopView collect_open_loop(const ResultsFolder& results);
void plot_open_loop(Context& c, const OpenLoopView& view);
void write_open_loop(Context& c, const OpenLoopView& view);

}  // namespace hst::report::detail
