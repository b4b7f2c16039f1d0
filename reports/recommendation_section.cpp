#include "reports/recommendation_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reports/verdict_section.hpp"
#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {
namespace {

// The run's iteration limit as the runner resolved it; "" when not recorded.
std::string iteration_limit(const ClosedLoopRecord& run) {
  return json_text(at(at(run.record, schema::key::kResolved), schema::resolved::kIterationLimit));
}

// A configuration's point from its runs.
ComputePoint compute_point(const std::string& family, const std::string& limit,
                           const std::vector<const ClosedLoopRecord*>& runs) {
  ComputePoint p{family, "", limit};
  std::vector<double> rms, median, p99;
  for (const ClosedLoopRecord* run : runs) {
    const record::ClosedLoopSummary& s = run->summary;
    rms.push_back(s.rms_error_settled);
    median.push_back(s.cpu_or_wall(s.solve_cpu_time_median_s, s.solve_time_median_s));
    p99.push_back(s.cpu_or_wall(s.solve_cpu_time_p99_s, s.solve_time_p99_s));
    namespace r = schema::resolved;
    const Json& solver = at(at(run->record, schema::key::kResolved), r::kSolver);
    p.start = json_text(at(at(solver, r::kSolverOptions), r::kInitialGuess));
  }
  p.rms = mean(rms);
  p.median = stats::quantile(median, 0.5);
  p.p99 = stats::quantile(p99, 0.5);
  p.runs = static_cast<int>(runs.size());
  return p;
}

// Marks the points no other is both faster and more accurate than, and
// returns the front as steps.
void mark_pareto_front(AccuracyView& view) {
  std::vector<ComputePoint*> all;
  for (auto& curve : view.curves) {
    for (ComputePoint& p : curve) all.push_back(&p);
  }
  std::sort(all.begin(), all.end(), [](const auto* a, const auto* b) {
    return a->median != b->median ? a->median < b->median : a->rms < b->rms;
  });
  double best = std::numeric_limits<double>::infinity();
  for (ComputePoint* p : all) {
    if (p->rms < best) {
      best = p->rms;
      p->pareto = true;
      view.front_time.push_back(p->median);
      view.front_rms.push_back(p->rms);
    }
  }
}

}  // namespace

AccuracyView collect_accuracy(const ResultsFolder& results, const std::string& scenario,
                              const std::map<std::string, std::string>& same_as) {
  std::map<std::string, std::map<std::string, std::vector<const ClosedLoopRecord*>>> families;
  std::vector<std::string> family_order;
  for (const ClosedLoopRecord& run : results.runs) {
    if (run.scenario != scenario || !run.draw().empty() ||
        !run.record.contains(schema::key::kSummary) || same_as.count(run.configuration())) {
      continue;
    }
    const std::string rest = without_field(run.variant, "iterations");
    const std::string family = rest.empty() ? run.controller : run.controller + " [" + rest + "]";
    if (!families.count(family)) family_order.push_back(family);
    families[family][iteration_limit(run)].push_back(&run);
  }
  AccuracyView view{scenario, unit_of(results, scenario), {}, {}, {}, {}, {}};
  for (const std::string& family : family_order) {
    std::vector<ComputePoint> points;
    for (const auto& [limit, runs] : families.at(family)) {
      ComputePoint p = compute_point(family, limit, runs);
      if (std::isfinite(p.rms) && p.median > 0.0) points.push_back(p);
    }
    std::sort(points.begin(), points.end(),
              [](const auto& a, const auto& b) { return a.median < b.median; });
    if (!points.empty()) view.curves.push_back(points);
  }
  if (view.curves.empty()) return view;
  mark_pareto_front(view);
  std::vector<std::string> families_shown;
  for (const auto& curve : view.curves) families_shown.push_back(curve.front().configuration);
  view.labels = short_labels(results, families_shown);
  for (std::size_t k = 0; k < view.curves.size(); ++k) {
    for (const ComputePoint& p : view.curves[k]) {
      view.rows.push_back({std::to_string(k + 1), p.configuration, p.start, p.limit, fmt(p.rms),
                           fmt_time(p.median), fmt_time(p.p99), std::to_string(p.runs),
                           p.pareto ? "yes" : ""});
    }
  }
  return view;
}

void plot_accuracy(Context& c, const AccuracyView& view, int figure) {
  PlotScript script({"grid", "key below", "logscale xy",
                     "xlabel 'solve CPU time per step (median over runs of each run''s median; "
                     "bar to p99)'",
                     "format x '%.0s %cs'"});
  script.set("ylabel 'RMS error after settling (" + view.unit + ")'")
      .set("title " + gnuplot_quote(view.scenario));
  // Beyond kKeyedSeries the key would squeeze the plot: the curves are
  // numbered at their first point instead, and the table keys the numbers.
  constexpr std::size_t kKeyedSeries = 8;
  const bool keyed = view.curves.size() <= kKeyedSeries;
  if (!keyed) script.line("unset key");
  std::vector<std::string> series;
  for (std::size_t k = 0; k < view.curves.size(); ++k) {
    const std::vector<ComputePoint>& curve = view.curves[k];
    if (!keyed) {
      script.set("label " + gnuplot_quote(std::to_string(k + 1)) + " at " +
                 fmt(curve.front().median, 6) + "," + fmt(curve.front().rms, 6) +
                 " offset -1.2,0 font ',9' noenhanced");
    }
    std::vector<double> x, y, p99;
    for (const ComputePoint& p : curve) {
      x.push_back(p.median);
      y.push_back(p.rms);
      p99.push_back(std::max(p.p99, p.median));
      if (curve.size() > 1) {  // a lone point is named by the key
        script.set("label " + gnuplot_quote(p.start + ", " + p.limit) + " at " + fmt(p.median, 6) +
                   "," + fmt(p.rms, 6) + " offset 0.6,0.6 font ',8' noenhanced");
      }
    }
    const std::string name = "ac" + std::to_string(figure) + "_" + std::to_string(k);
    const std::string point = " pt " + std::to_string(5 + k % 8) + " ps 1.1";
    script.data({name, {x, y, p99}});
    series.push_back("$" + name + " using 1:2:1:3 with xerrorbars" + point + series_colour(k) +
                     " notitle");
    series.push_back("$" + name + " using 1:2 with linespoints lw 1.2" + point + series_style(k) +
                     (keyed ? title(view.labels[k]) : std::string(" notitle")));
  }
  const std::string front = "front" + std::to_string(figure);
  script.data({front, {view.front_time, view.front_rms}});
  series.push_back("$" + front + " using 1:2 with steps lw 2 dt 2 lc rgb 'black'" +
                   title("Pareto front"));
  script.plot(series);
  add_figure(c, "accuracy_compute_" + std::to_string(figure), script.text(), 1100, 620,
             view.scenario +
                 ": accuracy against compute per configuration; labels are start, "
                 "iteration limit.");
}

void write_recommendation(Context& c) {
  c.doc.paragraph(
      "Per scenario, first the figure: each point is one configuration (mean over its seeds); "
      "the points of a swept controller are labelled by its start and iteration limit (i_max "
      "for the paper's method); a curve joins one controller's iteration budgets (an "
      "`iterations` sweep); the bar reaches its 99th-percentile solve time. The black steps are "
      "the Pareto front: no other configuration is both faster (median) and more accurate. Runs "
      "on random plant draws are left out of the figure and its table.");
  c.doc.paragraph(
      "Then the verdicts, on the nominal plant and over the random plants apart, each computed "
      "only on the runs its configurations share (the same plant and sensor seed), on two "
      "criteria: the closed-loop cost (the stage cost of eq. 10 / 29-30 at the true plant state, "
      "the scenario's weights for every configuration) and tracking (RMS error after settling). "
      "A configuration meets the targets when every run ended ok (runs not ok as a rate with its "
      "Clopper-Pearson 95 % interval), none missed its deadline and the upper 95 % bound of its "
      "mean RMS error after settling is at most " +
      fmt(c.options.velocity_target) + " rad/s for velocity, " + fmt(c.options.torque_target) +
      " N m for torque. Per criterion each is compared with the best by the paired difference "
      "against a margin (5 % of the best mean unless the campaign sets one): equivalent, worse or "
      "undetermined by one-sided 95 % bounds, Holm-adjusted over the table. The recommendation "
      "is the cheapest equivalent one by the paired per-run ratio of median solve CPU times "
      "(within 10 % is as cheap, and then the lower mean decides). Median solve is everywhere "
      "the median over runs of each run's median CPU time. Suboptimality is (J - J*)/|J*| of "
      "each closed-loop solve against the reference optimum J* of the same step's OCP "
      "(docs/results.md).");
  int figure = 0;
  for (const ScenarioVerdict& v : c.verdicts) {
    c.doc.subsection(v.scenario, v.anchor);
    const AccuracyView accuracy = collect_accuracy(c.results, v.scenario, v.same_as);
    if (!accuracy.curves.empty()) {
      plot_accuracy(c, accuracy, figure);
      c.doc.table(
          {"#", "configuration", "start", "iteration limit", "RMS settled (" + accuracy.unit + ")",
           "median solve", "p99 solve", "runs", "Pareto front"},
          accuracy.rows);
    }
    ++figure;
    write_verdict_tables(c, v);
    if (!v.same_as.empty()) {
      std::vector<std::string> listed;
      for (const auto& [repeat, first] : v.same_as)
        listed.push_back(repeat + " (as " + first + ")");
      c.doc.paragraph(
          "Listed once, under the configuration they repeat (the same scenario, controller and "
          "seeds as resolved, computed again under another experiment or variant): " +
          join(listed, "; ") + ".");
    }
  }
}

}  // namespace hst::report::detail
