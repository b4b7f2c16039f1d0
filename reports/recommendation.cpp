// The report's opening, per scenario: accuracy against compute (the
// figure, its Pareto front and its table) beside the recommendation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "reports/gnuplot.hpp"
#include "reports/report_page.hpp"
#include "results/run_identity.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

// The configurations of `scenario` whose every run repeats a run of one
// other, earlier configuration (a sweep value equal to a default, a
// parameter set restated; `hstbench run` names them too): each maps to the
// one it repeats, so that it is listed once.
std::map<std::string, std::string> repeated_configurations(const ResultsFolder& results,
                                                           const std::string& scenario) {
  std::map<std::string, std::string> first_with;         // content -> configuration
  std::map<std::string, std::set<std::string>> repeats;  // configuration -> first ones
  for (const ClosedLoopRecord& run : results.runs) {     // in the campaign's order
    if (run.scenario != scenario) continue;
    const std::string content = schema::closed_loop_content(
        at(run.record, schema::key::kDefinition), at(run.record, schema::key::kResolved));
    const std::string first = first_with.emplace(content, run.configuration()).first->second;
    repeats[run.configuration()].insert(first);
  }
  std::map<std::string, std::string> same_as;
  for (const auto& [configuration, firsts] : repeats) {
    if (firsts.size() == 1 && *firsts.begin() != configuration) {
      same_as.emplace(configuration, *firsts.begin());
    }
  }
  return same_as;
}

// ---- 2. Accuracy against compute ------------------------------------------

// The run's iteration limit as the runner resolved it; "" when not recorded.
std::string iteration_limit(const ClosedLoopRecord& run) {
  return json_text(at(at(run.record, schema::key::kResolved), schema::resolved::kIterationLimit));
}

struct ComputePoint {
  std::string configuration, start, limit;
  double rms = 0.0, median = 0.0, p99 = 0.0;
  int runs = 0;
  bool pareto = false;
};

// The scenario's RMS error after settling against the median solve time
// (the p99 as a bar to the right), one curve per solver family (the
// controller, other sweep fields kept apart) through its iteration budgets,
// and the Pareto front of all configurations; then its points as a table.
// Plant draws are left out, and so are the configurations in `same_as`
// (repeated_configurations).
void accuracy_figure(Context& c, const std::string& scenario,
                     const std::map<std::string, std::string>& same_as, int figure) {
  std::map<std::string, std::map<std::string, std::vector<const ClosedLoopRecord*>>> families;
  std::vector<std::string> family_order;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.scenario != scenario || !run.draw().empty() ||
        !run.record.contains(schema::key::kSummary) || same_as.count(run.configuration())) {
      continue;
    }
    const std::string rest = without_field(run.variant, "iterations");
    const std::string family = rest.empty() ? run.controller : run.controller + " [" + rest + "]";
    if (!families.count(family)) family_order.push_back(family);
    families[family][iteration_limit(run)].push_back(&run);
  }
  std::vector<std::vector<ComputePoint>> curves;
  std::vector<ComputePoint*> all;
  for (const std::string& family : family_order) {
    std::vector<ComputePoint> points;
    for (const auto& [limit, runs] : families.at(family)) {
      ComputePoint p{family, "", limit};
      std::vector<double> rms, median, p99;
      for (const ClosedLoopRecord* run : runs) {
        rms.push_back(summary_number(*run, schema::summary::kRmsErrorSettled));
        median.push_back(summary_number(*run, schema::summary::kSolveTimeMedian));
        p99.push_back(summary_number(*run, schema::summary::kSolveTimeP99));
        p.start = json_text(at(
            at(at(at(run->record, schema::key::kResolved), schema::resolved::kSolver), "options"),
            "initial_guess"));
      }
      p.rms = mean(rms), p.median = mean(median), p.p99 = mean(p99);
      p.runs = static_cast<int>(runs.size());
      if (std::isfinite(p.rms) && p.median > 0.0) points.push_back(p);
    }
    std::sort(points.begin(), points.end(),
              [](const auto& a, const auto& b) { return a.median < b.median; });
    if (!points.empty()) curves.push_back(points);
  }
  for (auto& curve : curves) {
    for (ComputePoint& p : curve) all.push_back(&p);
  }
  if (all.empty()) return;
  std::sort(all.begin(), all.end(), [](const auto* a, const auto* b) {
    return a->median != b->median ? a->median < b->median : a->rms < b->rms;
  });
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> front_x, front_y;
  for (ComputePoint* p : all) {
    if (p->rms < best) {
      best = p->rms;
      p->pareto = true;
      front_x.push_back(p->median);
      front_y.push_back(p->rms);
    }
  }
  const std::string unit = unit_of(c.results, scenario);
  std::string script =
      "set termoption noenhanced\nset grid\nset key below\nset logscale xy\n"
      "set xlabel 'solve time per step (median; bar to p99)'\nset format x '%.0s %cs'\n"
      "set ylabel 'RMS error after settling (" +
      unit + ")'\nset title " + gnuplot_quote(scenario) + "\n";
  std::vector<std::string> series;
  Rows rows;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    std::vector<double> x, y, p99;
    for (const ComputePoint& p : curves[k]) {
      x.push_back(p.median);
      y.push_back(p.rms);
      p99.push_back(std::max(p.p99, p.median));
      if (curves[k].size() > 1) {  // a lone point is named by the key
        script += "set label " + gnuplot_quote(p.start + ", " + p.limit) + " at " +
                  fmt(p.median, 6) + "," + fmt(p.rms, 6) + " offset 0.6,0.6 font ',8' noenhanced\n";
      }
      rows.push_back({p.configuration, p.start, p.limit, fmt(p.rms), fmt_time(p.median),
                      fmt_time(p.p99), std::to_string(p.runs), p.pareto ? "yes" : ""});
    }
    const std::string name = "ac" + std::to_string(figure) + "_" + std::to_string(k);
    script += data_block_text({name, {x, y, p99}});
    series.push_back("$" + name + " using 1:2:1:3 with xerrorbars pt " + std::to_string(5 + k % 8) +
                     " ps 1.1" + series_colour(k) + " notitle");
    series.push_back("$" + name + " using 1:2 with linespoints lw 1.2 pt " +
                     std::to_string(5 + k % 8) + " ps 1.1" + series_style(k) +
                     title(curves[k].front().configuration));
  }
  const std::string front = "front" + std::to_string(figure);
  script += data_block_text({front, {front_x, front_y}});
  series.push_back("$" + front + " using 1:2 with steps lw 2 dt 2 lc rgb 'black'" +
                   title("Pareto front"));
  script += "plot " + plot_list(series) + "\n";
  add_figure(c, "accuracy_compute_" + std::to_string(figure), script, 1100, 620,
             scenario +
                 ": accuracy against compute per configuration; labels are start, "
                 "iteration limit.");
  c.doc.table({"configuration", "start", "iteration limit", "RMS settled (" + unit + ")",
               "median solve", "p99 solve", "runs", "Pareto front"},
              rows);
}

// ---- 2. Recommendation -----------------------------------------------------

struct Candidate {
  std::string label;
  double rms_settled, max_error, median_time, p99_time, deadline_s;
  int misses = 0, runs = 0, chattering = 0;
  std::map<std::string, int> not_ok_statuses{};  // e.g. lost_reference -> 1
  bool accurate() const { return std::isfinite(rms_settled); }
  // "3 ok", or how many of the runs ended with which status other than ok.
  std::string runs_text() const {
    if (not_ok_statuses.empty()) return std::to_string(runs) + " ok";
    std::string text = std::to_string(runs) + ":";
    for (const auto& [status, count] : not_ok_statuses) {
      text += (text.back() == ':' ? " " : ", ") + std::to_string(count) + " " + status;
    }
    return text;
  }
};

// " It cannot be told apart from B ..." when the paired comparison of the
// two configurations on the same draws and seeds says so, else "".
std::string tied_at_95(const Json& robustness, const std::string& scenario, const std::string& a,
                       const std::string& b) {
  const Json& pairs = at(robustness, "pairs");
  if (!pairs.is_array()) return "";
  for (const Json& row : pairs) {
    const std::string first = json_text(at(row, "configuration_a"));
    const std::string second = json_text(at(row, "configuration_b"));
    if (json_text(at(row, "scenario")) != scenario ||
        !((first == a && second == b) || (first == b && second == a))) {
      continue;
    }
    if (at(row, "distinguishable") != false) return "";
    return " It cannot be told apart at 95 % from " + b + ": the mean paired difference over " +
           json_text(at(row, "pairs")) + " draws and seeds has the interval [" +
           fmt(number(at(row, "mean_difference_ci_low"))) + ", " +
           fmt(number(at(row, "mean_difference_ci_high"))) + "] (Robustness).";
  }
  return "";
}

}  // namespace

void recommendation(Context& c) {
  c.doc.section("recommendation", "Accuracy against compute, and the recommendation");
  c.doc.paragraph(
      "Per scenario, first the figure: each point is one configuration (mean over its seeds); "
      "the points of a swept controller are labelled by its start and iteration limit (i_max "
      "for the paper's method); a curve joins one controller's iteration budgets (an "
      "`iterations` sweep); the bar reaches its 99th-percentile solve time. The black steps are "
      "the Pareto front: no other configuration is both faster (median) and more accurate. Runs "
      "on random plant draws are left out of the figure and its table.");
  c.doc.paragraph(
      "Per scenario, the solver configurations that meet the accuracy target (RMS tracking error "
      "after settling at most " +
      fmt(c.options.velocity_target) + " rad/s for velocity, " + fmt(c.options.torque_target) +
      " N m for torque) within the time budget (no solve slower "
      "than its deadline: the budget's wall time, else the sampling time), ranked by their "
      "error (to two significant digits), then by their 99th-percentile solve time. Each figure "
      "is the mean over the configuration's runs, which the runs column counts (seeds and plant "
      "draws: a configuration that a robustness experiment also ran is ranked over all its runs, "
      "nominal and drawn). The max error is the largest after settling (before it, every "
      "controller starts from the same error). A configuration with a run that did not end ok (a "
      "failure, or "
      "lost_reference: the "
      "RMS error over a sliding window after settling above a fraction of the reference, see "
      "Failures) does not meet them.");
  int figure = 0;
  for (const std::string& scenario : scenarios_of(c.results)) {
    std::map<std::string, std::vector<const ClosedLoopRecord*>> by_label;
    std::string objective;
    const auto same_as = repeated_configurations(c.results, scenario);
    for (const ClosedLoopRecord& run : c.results.runs) {
      if (run.scenario != scenario || same_as.count(run.configuration())) continue;
      by_label[run.configuration()].push_back(&run);
      objective = run.objective;
    }
    const double target =
        objective == "torque" ? c.options.torque_target : c.options.velocity_target;
    std::vector<Candidate> candidates;
    for (const auto& [label, runs] : by_label) {
      Candidate k{label, 0, 0, 0, 0, 0};
      std::vector<double> rms, max_error, median, p99;
      for (const ClosedLoopRecord* run : runs) {
        ++k.runs;
        if (run->status != schema::status::kOk) ++k.not_ok_statuses[run->status];
        rms.push_back(summary_number(*run, schema::summary::kRmsErrorSettled));
        max_error.push_back(summary_number(*run, schema::summary::kMaxErrorSettled));
        k.chattering += summary_number(*run, schema::summary::kChatter) == 1.0;
        median.push_back(summary_number(*run, schema::summary::kSolveTimeMedian));
        p99.push_back(summary_number(*run, schema::summary::kSolveTimeP99));
        k.misses +=
            static_cast<int>(std::max(0.0, summary_number(*run, schema::summary::kDeadlineMisses)));
        k.deadline_s = resolved_number(*run, schema::resolved::kDeadline);
      }
      k.rms_settled = mean(rms);
      k.max_error = mean(max_error);
      k.median_time = mean(median);
      k.p99_time = mean(p99);
      candidates.push_back(k);
    }
    const auto meets = [&](const Candidate& k) {
      return k.not_ok_statuses.empty() && k.rms_settled <= target && k.misses == 0;
    };
    std::sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
      if (meets(a) != meets(b)) return meets(a);
      // Within the budget every configuration is fast enough: the more
      // accurate one is better (errors equal to two digits are a tie: the
      // exact solvers find the same optimum), the faster one breaks ties.
      const auto two_digits = [](double v) {
        return std::isfinite(v) ? std::stod(fmt(v, 2)) : std::numeric_limits<double>::infinity();
      };
      const double ea = two_digits(a.rms_settled), eb = two_digits(b.rms_settled);
      if (ea != eb) return ea < eb;
      return a.p99_time < b.p99_time;
    });
    c.doc.subsection(scenario);
    accuracy_figure(c, scenario, same_as, figure++);
    if (candidates.empty() || !meets(candidates.front())) {
      c.doc.paragraph("No configuration meets both targets in this scenario.");
    } else {
      const Candidate& best = candidates.front();
      c.doc.paragraph(
          "Recommended: " + best.label + " (RMS error after settling " + fmt(best.rms_settled) +
          ", 99th-percentile solve " + fmt_time(best.p99_time) + " against a deadline of " +
          fmt_time(best.deadline_s) + ")." +
          (candidates.size() > 1 && meets(candidates[1])
               ? tied_at_95(c.results.robustness, scenario, best.label, candidates[1].label)
               : ""));
    }
    Rows rows;
    int rank = 0;
    for (const Candidate& k : candidates) {
      rows.push_back({meets(k) ? std::to_string(++rank) : "-", k.label, fmt(k.rms_settled),
                      fmt(k.max_error), fmt_time(k.median_time), fmt_time(k.p99_time),
                      std::to_string(k.misses), k.runs_text(), std::to_string(k.chattering),
                      meets(k) ? "yes" : "no"});
    }
    const std::string unit = " (" + unit_of(c.results, scenario) + ")";
    c.doc.table({"rank", "controller", "RMS error settled" + unit, "max error settled" + unit,
                 "median solve", "p99 solve", "deadline misses", "runs", "runs that chatter",
                 "meets targets"},
                rows);
    if (!same_as.empty()) {
      std::string listed;
      for (const auto& [repeat, first] : same_as) {
        if (!listed.empty()) listed += "; ";
        listed += repeat;
        listed += " (as " + first + ")";
      }
      c.doc.paragraph(
          "Listed once, under the configuration they repeat (the same scenario, controller and "
          "seeds as resolved, computed again under another experiment or variant): " +
          listed + ".");
    }
  }
}

}  // namespace hst::report::detail
