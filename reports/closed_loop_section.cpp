// The report's closed-loop and timing sections: the figures like the
// paper's Figs. 8-17, every run's numbers, the chatter figure, where eq. 18
// is positive, and the solve-time distribution.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "reports/gnuplot.hpp"
#include "reports/report_page.hpp"
#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {
namespace {

// ---- 3. Closed-loop figures ------------------------------------------------

// The most series a figure draws: the distinct line styles.
constexpr std::size_t kMaxSeries = 16;

// One run per configuration for the figures, in the campaign's order: the
// lowest seed, no sweep variant unless the scenario has only variants, and
// then those of its first experiment only; at most kMaxSeries.
std::vector<const ClosedLoopRecord*> figure_runs(const ResultsFolder& r,
                                                 const std::string& scenario) {
  std::vector<const ClosedLoopRecord*> chosen;
  for (bool variants : {false, true}) {
    std::string experiment;
    for (const ClosedLoopRecord& run : r.runs) {
      if (run.scenario != scenario || run.trajectory.size() == 0) continue;
      if (!variants && !run.variant.empty()) continue;
      if (variants && !run.draw().empty()) continue;
      if (experiment.empty()) experiment = run.experiment;
      if (variants && run.experiment != experiment) continue;
      const auto same = std::find_if(chosen.begin(), chosen.end(), [&](const auto* other) {
        return other->label() == run.label();
      });
      if (same == chosen.end()) {
        chosen.push_back(&run);
      } else if (run.seed < (*same)->seed) {
        *same = &run;
      }
    }
    if (!chosen.empty()) break;
  }
  if (chosen.size() > kMaxSeries) chosen.resize(kMaxSeries);
  return chosen;
}

// One note naming the series drawn under a later one that they follow
// within 0.5 % of the output panel's range everywhere: the later one hides them.
std::string hidden_series(const std::vector<const ClosedLoopRecord*>& runs,
                          const std::vector<std::vector<double>>& outputs) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const auto& y : outputs) {
    for (double v : y) {
      if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    }
  }
  std::map<std::size_t, std::string> under;  // the covering series -> the hidden ones
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    for (std::size_t k = outputs.size(); k-- > j + 1;) {
      if (outputs[j].size() != outputs[k].size() || outputs[j].empty()) continue;
      double apart = 0.0;
      for (std::size_t i = 0; i < outputs[j].size(); ++i) {
        apart = std::max(apart, std::abs(outputs[j][i] - outputs[k][i]));
      }
      if (apart <= 0.005 * (high - low)) {
        std::string& names = under[k];
        names += (names.empty() ? "" : ", ") + runs[j]->label() + " (" + fmt(apart, 2) + ")";
        break;
      }
    }
  }
  std::string note;
  for (const auto& [k, names] : under) {
    if (!note.empty()) note += ' ';  // appended piece by piece: gcc 12's -Wrestrict
    note += "Drawn but hidden under ";
    note += runs[k]->label();
    note += "'s output (largest difference in brackets): " + names + ".";
  }
  return note;
}

// The chatter itself: both inputs over 3 s from just before the longest
// alternation, for up to six chattering configurations (nominal runs, the
// lowest seed, in the campaign's order).
void chatter_figure(Context& c) {
  struct Shown {
    const ClosedLoopRecord* run;
    std::pair<double, int> alternation;  // its start and steps
    std::vector<std::string> same;       // configurations with the very same chatter
  };
  std::vector<Shown> shown;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (!run.draw().empty() || run.trajectory.size() == 0 ||
        summary_number(run, schema::summary::kChatter) != 1.0) {
      continue;
    }
    // As the summary has it; a damaged count is no count (no cast out of range).
    const double steps = summary_number(run, schema::summary::kLongestAlternation);
    const std::pair alternation{summary_number(run, schema::summary::kLongestAlternationStart),
                                steps >= 0.0 && steps <= 1e9 ? static_cast<int>(steps) : 0};
    const auto same = std::find_if(shown.begin(), shown.end(), [&](const Shown& other) {
      return other.run->scenario == run.scenario &&
             (other.run->label() == run.label() || other.alternation == alternation);
    });
    if (same == shown.end()) {
      if (shown.size() < 6) shown.push_back({&run, alternation, {}});
    } else if (same->run->label() != run.label() &&
               std::find(same->same.begin(), same->same.end(), run.label()) == same->same.end()) {
      same->same.push_back(run.label());
    }
  }
  if (shown.empty()) return;
  std::string script =
      "set termoption noenhanced\nset grid\nset key bottom right\n"
      "set xlabel 't (s)'\nset ylabel 'input (-)'\nset yrange [-1.05:1.05]\n"
      "set multiplot layout " +
      std::to_string((shown.size() + 1) / 2) + ",2\n";
  std::string alike;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    namespace col = schema::trajectory;
    const ClosedLoopRecord& run = *shown[k].run;
    const Table& t = run.trajectory;
    const auto time = t.numbers(col::kTime), u_M = t.numbers(col::kUM), u_P = t.numbers(col::kUP);
    const auto [start, steps] = shown[k].alternation;
    const double from = std::isfinite(start) ? start - 0.5 : resolved_settling(run);
    std::vector<double> x, a, b;
    for (std::size_t i = 0; i < time.size(); ++i) {
      if (time[i] >= from && time[i] <= from + 3.0) {
        x.push_back(time[i]);
        a.push_back(u_M[i]);
        b.push_back(u_P[i]);
      }
    }
    if (!shown[k].same.empty()) {
      std::string names;
      for (const std::string& label : shown[k].same) names += (names.empty() ? "" : ", ") + label;
      alike += " On " + run.scenario + ", " + names + " chatter as " + run.label() +
               " does, step for step.";
    }
    const std::string name = "ch" + std::to_string(k);
    script +=
        data_block_text({name, {x, a, b}}) + "set title " +
        gnuplot_quote(run.scenario + " / " + run.label() + " seed " + std::to_string(run.seed) +
                      ": " + std::to_string(steps) + " steps alternating") +
        "\nplot $" + name + " using 1:2 with linespoints pt 7 ps 0.4 lw 1.2" + series_style(0) +
        title("u_M") + ", $" + name + " using 1:3 with linespoints pt 5 ps 0.4 lw 1.2" +
        series_style(5) + title("u_P") + "\n";
  }
  script += "unset multiplot\n";
  add_figure(c, "chatter", script, 1100, 330 * static_cast<int>((shown.size() + 1) / 2),
             "Input chatter: both inputs over 3 s from just before the longest alternation, for "
             "the first chattering configurations (u_M in [eps_M, 1], u_P in [-1, 1])." +
                 alike);
}

// Where eq. 18 is positive, per scenario and configuration (seeds and draws
// pooled): on holds (the reference still), on ramps, and within 1 s of a
// change of operating range (alpha_M leaving or reaching full displacement).
void criterion_locations(Context& c) {
  struct Counts {
    int steps[3] = {0, 0, 0}, positive[3] = {0, 0, 0};
  };
  std::map<std::pair<std::string, std::string>, Counts> counts;
  std::vector<std::pair<std::string, std::string>> order;
  for (const ClosedLoopRecord& run : c.results.runs) {
    namespace col = schema::trajectory;
    const Table& t = run.trajectory;
    const auto time = t.numbers(col::kTime), ref = t.numbers(col::kReference),
               S = t.numbers(col::kStabilityCriterion), alpha_M = t.numbers(col::kAlphaM);
    if (S.empty() || time.size() != S.size()) continue;
    std::vector<double> range_changes;
    for (std::size_t i = 1; i < alpha_M.size(); ++i) {
      if ((alpha_M[i] < 0.99) != (alpha_M[i - 1] < 0.99)) range_changes.push_back(time[i]);
    }
    const auto key = std::make_pair(run.scenario, run.configuration());
    if (!counts.count(key)) order.push_back(key);
    Counts& n = counts[key];
    for (std::size_t i = 0; i + 1 < S.size(); ++i) {
      if (!std::isfinite(S[i])) continue;
      const bool near_change =
          std::any_of(range_changes.begin(), range_changes.end(),
                      [&](double at) { return std::abs(at - time[i]) <= 1.0; });
      const int where = near_change ? 2 : ref[i + 1] != ref[i] ? 1 : 0;
      ++n.steps[where];
      n.positive[where] += S[i] > 0.0;
    }
  }
  if (counts.empty()) return;
  Rows rows;
  for (const auto& key : order) {
    const Counts& n = counts.at(key);
    std::vector<std::string> row{key.first, key.second};
    int steps = 0, positive = 0;
    for (int where = 0; where < 3; ++where) {
      row.push_back(n.steps[where]
                        ? percent(static_cast<double>(n.positive[where]) / n.steps[where]) +
                              " of " + std::to_string(n.steps[where])
                        : "-");
      steps += n.steps[where];
      positive += n.positive[where];
    }
    row.push_back(steps ? percent(static_cast<double>(positive) / steps) : "-");
    rows.push_back(row);
  }
  c.doc.subsection("Where the stability criterion (eq. 18) is positive");
  c.doc.paragraph(
      "The paper reports S < 0 at every step. The share of steps with S > 0 by where they fall: "
      "holds (the reference still), ramps, and within 1 s of a change of operating range "
      "(alpha_M crossing 0.99: the motor leaving or reaching full displacement); seeds and "
      "plant draws pooled.");
  c.doc.table({"scenario", "configuration", "S > 0 on holds", "on ramps", "near a range change",
               "all steps"},
              rows);
}

}  // namespace

void closed_loop_figures(Context& c) {
  int index = 0;
  for (const std::string& scenario : scenarios_of(c.results)) {
    const auto runs = figure_runs(c.results, scenario);
    if (runs.empty()) continue;
    const bool torque = runs.front()->objective == "torque";
    std::string script = "set termoption noenhanced\nset grid\n";
    std::vector<std::string> output, error, alpha_M, alpha_P, criterion, criterion_positive,
        pressure;
    double eps_M = 0.0;
    bool varying = false;
    std::vector<std::vector<double>> outputs;
    std::vector<std::string> key;
    std::vector<double> settled_error(runs.size(), 0.0);
    const double settling_s = resolved_settling(*runs.front());
    std::vector<std::string> full_labels;
    for (const ClosedLoopRecord* run : runs) full_labels.push_back(run->label());
    const std::vector<std::string> labels = short_labels(c.results, full_labels);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Table& t = runs[k]->trajectory;
      namespace col = schema::trajectory;
      const auto time = t.numbers(col::kTime), ref = t.numbers(col::kReference),
                 y = t.numbers(col::kOutput);
      const auto S = t.numbers(col::kStabilityCriterion);
      std::vector<double> e(y.size()), magnitude(S.size()), positive(S.size()), bar(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) e[i] = y[i] - ref[i];
      for (std::size_t i = 0; i < S.size(); ++i) {
        magnitude[i] = S[i] != 0.0 ? std::abs(S[i]) : std::nan("");
        positive[i] = S[i] > 0.0 ? S[i] : std::nan("");
      }
      const auto dp = t.numbers(col::kPressure);
      for (std::size_t i = 0; i < dp.size(); ++i) bar[i] = dp[i] * 1e-5;
      const std::string name = "run" + std::to_string(k);
      script += data_block_text({name,
                                 {time, ref, y, e, t.numbers(col::kAlphaM), t.numbers(col::kAlphaP),
                                  t.numbers(col::kUM), t.numbers(col::kUP), magnitude, positive,
                                  t.numbers(col::kPumpSpeed), t.numbers(col::kLoadTorque), bar}});
      const std::string label = " notitle";  // the key has a panel of its own
      const std::string style = " with lines lw 1.2" + series_style(k);
      key.push_back("NaN" + style + title(labels[k]));
      output.push_back("$" + name + " using 1:3" + style + label);
      error.push_back("$" + name + " using 1:4" + style + label);
      alpha_M.push_back("$" + name + " using 1:5" + style + label);
      alpha_P.push_back("$" + name + " using 1:6" + style + label);
      criterion.push_back("$" + name + " using 1:9" + style + label);
      criterion_positive.push_back("$" + name + " using 1:10 with points pt " +
                                   std::to_string(1 + k % 13) + " ps 0.6" + series_colour(k) +
                                   " notitle");
      outputs.push_back(y);
      for (std::size_t i = 0; i < e.size(); ++i) {
        if (time[i] >= settling_s) settled_error[k] = std::max(settled_error[k], std::abs(e[i]));
      }
      pressure.push_back("$" + name + " using 1:13" + style + label);
      const auto pump = t.numbers(col::kPumpSpeed), load = t.numbers(col::kLoadTorque);
      for (std::size_t i = 1; i < pump.size(); ++i) {
        varying = varying || pump[i] != pump[0] || load[i] != load[0];
      }
      const double lower_u_M = resolved_number(*runs[k], schema::resolved::kUMBounds, 0);
      if (std::isfinite(lower_u_M)) eps_M = lower_u_M;
    }
    const std::string bound = " with lines dt 2 lc rgb 'gray40'";
    script += "set multiplot layout 4,2 title " + gnuplot_quote(scenario) + "\n";
    script += "set xlabel 't (s)'\nset key top right\n";
    script +=
        std::string("set ylabel '") + (torque ? "hydraulic torque (N m)" : "omega_M (rad/s)") +
        "'\nplot $run0 using 1:2 with lines dt 2 lw 2 lc rgb 'black' title 'reference', \\\n     " +
        plot_list(output) + "\n";
    // The error panel is scaled for all but the worst series after settling,
    // so that one diverging prediction model does not flatten the others.
    std::vector<double> sorted_error = settled_error;
    std::sort(sorted_error.begin(), sorted_error.end());
    const double error_range =
        1.2 *
        (sorted_error.size() > 2 ? sorted_error[sorted_error.size() - 2] : sorted_error.back());
    std::string clipped;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (settled_error[k] > error_range && error_range > 0.0) {
        clipped += (clipped.empty() ? "" : ", ") + runs[k]->label() + " (up to " +
                   fmt(settled_error[k]) + ")";
      }
    }
    script += std::string("set ylabel '") + (torque ? "error (N m)" : "error (rad/s)") + "'\n" +
              (error_range > 0.0
                   ? "set yrange [" + fmt(-error_range, 4) + ":" + fmt(error_range, 4) + "]\n"
                   : "") +
              "plot " + plot_list(error) + "\nset autoscale y\n";
    script += "set ylabel 'alpha_M (-)'\nplot " + plot_list(alpha_M) + ", \\\n     " +
              fmt(eps_M, 6) + bound + " title 'bounds of u_M', 1" + bound + " notitle\n";
    script += "set ylabel 'alpha_P (-)'\nplot " + plot_list(alpha_P) + ", \\\n     -1" + bound +
              " title 'bounds of u_P', 1" + bound + " notitle\n";
    script +=
        "set logscale y\nset format y '10^{%L}'\nset termoption enhanced\n"
        "set ylabel '|S| (eq. 18)'\nplot " +
        plot_list(criterion) + ", \\\n     " + plot_list(criterion_positive) + "\n";
    script += "unset logscale y\nset format y '%g'\nset termoption noenhanced\n";
    if (varying) {
      script +=
          "set ylabel 'pump speed (rad/s)'\nset y2label 'load torque (N m)'\n"
          "set y2tics\nplot $run0 using 1:11 with lines lw 2 lc rgb 'gray30' title 'pump speed', "
          "$run0 using 1:12 axes x1y2 with lines lw 2 dt 3 lc rgb 'gray60' title 'load torque'\n"
          "unset y2tics\nunset y2label\n";
    } else {
      script += "set ylabel 'dp (bar)'\nplot " + plot_list(pressure) + "\n";
    }
    // The key panel: every series once, and what the eq. 18 markers mean.
    key.push_back(
        "NaN with points pt 7 ps 0.6 lc rgb 'gray40' title 'S > 0 (eq. 18 panel): a "
        "marker in the series colour'");
    script +=
        "unset border\nunset tics\nunset xlabel\nunset ylabel\nunset y2tics\nunset y2label\n"
        "set key center center maxrows " +
        std::to_string(std::max<std::size_t>(4, (key.size() + 1) / 2)) +
        " width 2\nset yrange [0:1]\nplot " + plot_list(key) + "\nunset multiplot\n";
    add_figure(c, "closed_loop_" + std::to_string(index++), script, 1100, 1500,
               scenario +
                   ": reference and output, tracking error, both displacements with the "
                   "input bounds, the stability criterion of eq. 18 (magnitude; a marker in the "
                   "controller's colour where positive), " +
                   (varying ? "pump speed and load (gray, the same for every controller)."
                            : "the pressure."));
    if (const std::string note = hidden_series(runs, outputs); !note.empty()) c.doc.note(note);
    if (!clipped.empty()) {
      c.doc.note("The error panel is scaled for the other series after settling; " + clipped +
                 " leaves it.");
    }
  }
  // The numbers behind the figures, every run.
  Rows rows;
  for (const ClosedLoopRecord& run : c.results.runs) {
    namespace k = schema::summary;
    if (!run.record.contains(schema::key::kSummary)) continue;
    const Json& e = at(at(run.record, schema::key::kSummary), k::kEstimationRmsError);
    const bool chatter = summary_number(run, k::kChatter) == 1.0;
    rows.push_back(
        {run.scenario, run.label(), std::to_string(run.seed), run.status, unit_of(run),
         summary_text(run, k::kRmsError), summary_text(run, k::kRmsErrorSettled),
         summary_text(run, k::kMaxErrorSettled), summary_text(run, k::kIntegralAbsError),
         summary_text(run, k::kNegativeCriterionFraction),
         summary_text(run, k::kTotalVariationUM) + " / " + summary_text(run, k::kTotalVariationUP),
         summary_text(run, k::kSignChangesUM) + " / " + summary_text(run, k::kSignChangesUP),
         (chatter ? "yes, " : "no, ") + summary_text(run, k::kLongestAlternation),
         fmt(number(at(e, k::kEstimatedStates[3]))), fmt(number(at(e, k::kEstimatedStates[5])))});
  }
  c.doc.subsection("Tracking, criterion, inputs and estimation, every run");
  c.doc.paragraph(
      "Errors in the scenario's unit; IAE in that unit times s. After settling, the inputs' total "
      "variation (sum of |u_k - u_k-1|) and the sign changes of their increments; a run chatters "
      "when increments of at least " +
      fmt(schema::summary::kChatterIncrement) + " alternate in sign for " +
      std::to_string(schema::summary::kChatterSteps) +
      " steps or more (the longest such run, in steps, follows the flag).");
  c.doc.begin_details("Every run (" + std::to_string(rows.size()) + " rows)");
  c.doc.table(
      {"scenario", "controller", "seed", "status", "unit", "RMS error", "RMS settled",
       "max error settled", "IAE", "S < 0 fraction", "TV u_M / u_P (-)", "sign changes u_M / u_P",
       "chatter, longest alternation (steps)", "est. omega RMS (rad/s)", "est. tau_U RMS (N m)"},
      rows);
  c.doc.end_details();
  chatter_figure(c);
  criterion_locations(c);
}

// ---- 4. Timing -------------------------------------------------------------

void timing(Context& c) {
  std::map<std::string, std::vector<double>> times;  // per controller, every step of every run
  std::set<double> deadlines;                        // the sampling time or the budgets
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (!run.variant.empty()) continue;
    for (double t : run.trajectory.numbers(schema::trajectory::kSolveTime)) {
      if (std::isfinite(t) && t > 0.0) times[run.controller].push_back(t);
    }
    deadlines.insert(resolved_number(run, schema::resolved::kDeadline));
  }
  if (times.empty()) {
    c.doc.paragraph("No per-step solve times in this folder.");
    return;
  }
  std::string script =
      "set termoption noenhanced\nset grid\nset key below\nset logscale x\n"
      "set xlabel 'solve time per step'\nset format x '%.0s %cs'\nset ylabel 'fraction of steps'\n"
      "set yrange [0:1.02]\n";
  std::vector<std::string> curves;
  Rows rows;
  int k = 0;
  for (auto& [controller, values] : times) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size(), stride = std::max<std::size_t>(1, n / 1500);
    std::vector<double> x, y;
    for (std::size_t i = 0; i < n; i += stride) {
      x.push_back(values[i]);
      y.push_back(static_cast<double>(i + 1) / n);
    }
    x.push_back(values.back());
    y.push_back(1.0);
    const std::string name = "cdf" + std::to_string(k++);
    script += data_block_text({name, {x, y}});
    curves.push_back("$" + name + " using 1:2 with steps lw 1.5" + title(controller));
    rows.push_back({controller, std::to_string(n), fmt_time(stats::quantile_of_sorted(values, 0.5)),
                    fmt_time(stats::quantile_of_sorted(values, 0.99)),
                    fmt_time(stats::quantile_of_sorted(values, 1.0))});
  }
  for (double deadline : deadlines) {
    if (!std::isfinite(deadline)) continue;
    script += "set arrow from " + fmt(deadline, 6) + ", graph 0 to " + fmt(deadline, 6) +
              ", graph 1 nohead dt 2 lw 2 lc rgb 'red'\nset label 'deadline " + fmt_time(deadline) +
              "' at " + fmt(deadline, 6) + ", graph 0.5 right offset -1,0 tc rgb 'red'\n";
  }
  script += "plot " + plot_list(curves) + "\n";
  add_figure(c, "solve_time_cdf", script, 1000, 520,
             "Distribution of the solve time per closed-loop step, per controller, all scenarios "
             "(sweep variants left out); red: the deadlines (the budget's wall time, else the "
             "sampling time).");
  // Wall time, against the deadline; the verdicts' "median solve" is the
  // per-run CPU time (docs/results.md), a different figure.
  c.doc.table({"controller", "steps (pooled)", "wall time: median of the steps", "p99", "max"},
              rows);
}

}  // namespace hst::report::detail
