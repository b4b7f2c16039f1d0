#include "reports/timing_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {

TimingView collect_timing(const ResultsFolder& results) {
  std::map<std::string, std::vector<double>> times;  // per controller, every step of every run
  std::set<double> deadlines;
  for (const ClosedLoopRecord& run : results.runs) {
    if (!run.variant.empty()) continue;
    for (double t : run.trajectory.numbers(schema::trajectory::kSolveTime)) {
      if (std::isfinite(t) && t > 0.0) times[run.controller].push_back(t);
    }
    deadlines.insert(resolved_number(run, schema::resolved::kDeadline));
  }
  TimingView view;
  if (times.empty()) return view;
  for (double deadline : deadlines) {
    if (std::isfinite(deadline)) view.deadlines.push_back(deadline);
  }
  for (auto& [controller, values] : times) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size(), stride = std::max<std::size_t>(1, n / 1500);
    TimeDistribution d{controller, {}, {}};
    for (std::size_t i = 0; i < n; i += stride) {
      d.time.push_back(values[i]);
      d.fraction.push_back(static_cast<double>(i + 1) / n);
    }
    d.time.push_back(values.back());
    d.fraction.push_back(1.0);
    view.distributions.push_back(std::move(d));
    view.rows.push_back({controller, std::to_string(n),
                         fmt_time(stats::quantile_of_sorted(values, 0.5)),
                         fmt_time(stats::quantile_of_sorted(values, 0.99)),
                         fmt_time(stats::quantile_of_sorted(values, 1.0))});
  }
  return view;
}

void plot_timing(Context& c, const TimingView& view) {
  PlotScript script({"grid", "key below", "logscale x", "xlabel 'solve time per step'",
                     "format x '%.0s %cs'", "ylabel 'fraction of steps'", "yrange [0:1.02]"});
  std::vector<std::string> curves;
  for (std::size_t k = 0; k < view.distributions.size(); ++k) {
    const TimeDistribution& d = view.distributions[k];
    const std::string name = "cdf" + std::to_string(k);
    script.data({name, {d.time, d.fraction}});
    curves.push_back("$" + name + " using 1:2 with steps lw 1.5" + title(d.controller));
  }
  for (double deadline : view.deadlines) {
    const std::string at = fmt(deadline, 6);
    script
        .set("arrow from " + at + ", graph 0 to " + at + ", graph 1 nohead dt 2 lw 2 lc rgb 'red'")
        .set("label 'deadline " + fmt_time(deadline) + "' at " + at +
             ", graph 0.5 right offset -1,0 tc rgb 'red'");
  }
  script.plot(curves);
  add_figure(c, "solve_time_cdf", script.text(), 1000, 520,
             "Distribution of the solve time per closed-loop step, per controller, all scenarios "
             "(sweep variants left out); red: the deadlines (the budget's wall time, else the "
             "sampling time).");
}

void write_timing(Context& c, const TimingView& view) {
  if (view.distributions.empty()) {
    c.doc.paragraph("No per-step solve times in this folder.");
    return;
  }
  plot_timing(c, view);
  // Wall time, against the deadline; the verdicts' "median solve" is the
  // per-run CPU time (docs/results.md), a different figure.
  c.doc.table({"controller", "steps (pooled)", "wall time: median of the steps", "p99", "max"},
              view.rows);
}

}  // namespace hst::report::detail
