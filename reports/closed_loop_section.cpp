#include "reports/closed_loop_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

namespace col = schema::trajectory;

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
std::string hidden_series(const std::vector<TrajectorySeries>& series) {
  std::vector<std::vector<double>> outputs;
  for (const TrajectorySeries& s : series) outputs.push_back(s.output);
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const auto& y : outputs) {
    for (double v : y) {
      if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    }
  }
  std::map<std::size_t, std::vector<std::string>> under;  // the covering series -> the hidden ones
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    for (std::size_t k = outputs.size(); k-- > j + 1;) {
      if (outputs[j].size() != outputs[k].size() || outputs[j].empty()) continue;
      double apart = 0.0;
      for (std::size_t i = 0; i < outputs[j].size(); ++i) {
        apart = std::max(apart, std::abs(outputs[j][i] - outputs[k][i]));
      }
      if (apart <= 0.005 * (high - low)) {
        under[k].push_back(series[j].full_label + " (" + fmt(apart, 2) + ")");
        break;
      }
    }
  }
  std::string note;
  for (const auto& [k, names] : under) {
    if (!note.empty()) note += ' ';  // appended piece by piece: gcc 12's -Wrestrict
    note += "Drawn but hidden under ";
    note += series[k].full_label;
    note += "'s output (largest difference in brackets): " + join(names, ", ") + ".";
  }
  return note;
}

// A run's series, from its trajectory.
TrajectorySeries series_of(const ClosedLoopRecord& run, const std::string& label,
                           double settling_s) {
  const Table& t = run.trajectory;
  TrajectorySeries s;
  s.label = label;
  s.full_label = run.label();
  s.time = t.numbers(col::kTime);
  s.reference = t.numbers(col::kReference);
  s.output = t.numbers(col::kOutput);
  s.alpha_M = t.numbers(col::kAlphaM);
  s.alpha_P = t.numbers(col::kAlphaP);
  s.u_M = t.numbers(col::kUM);
  s.u_P = t.numbers(col::kUP);
  s.pump_speed = t.numbers(col::kPumpSpeed);
  s.load_torque = t.numbers(col::kLoadTorque);
  const auto S = t.numbers(col::kStabilityCriterion);
  s.error.resize(s.output.size());
  for (std::size_t i = 0; i < s.output.size(); ++i) s.error[i] = s.output[i] - s.reference[i];
  for (double v : S) {
    s.criterion_magnitude.push_back(v != 0.0 ? std::abs(v) : std::nan(""));
    s.criterion_positive.push_back(v > 0.0 ? v : std::nan(""));
  }
  for (double dp : t.numbers(col::kPressure)) s.pressure_bar.push_back(dp * 1e-5);
  for (std::size_t i = 0; i < s.error.size(); ++i) {
    if (s.time[i] >= settling_s) s.settled_error = std::max(s.settled_error, std::abs(s.error[i]));
  }
  return s;
}

// The error panel is scaled for all but the worst series after settling,
// so that one diverging prediction model does not flatten the others.
void scale_error_panel(ScenarioFigure& f) {
  std::vector<double> sorted;
  for (const TrajectorySeries& s : f.series) sorted.push_back(s.settled_error);
  std::sort(sorted.begin(), sorted.end());
  f.error_range = 1.2 * (sorted.size() > 2 ? sorted[sorted.size() - 2] : sorted.back());
  std::vector<std::string> clipped;
  for (const TrajectorySeries& s : f.series) {
    if (s.settled_error > f.error_range && f.error_range > 0.0) {
      clipped.push_back(s.full_label + " (up to " + fmt(s.settled_error) + ")");
    }
  }
  f.clipped = join(clipped, ", ");
}

ScenarioFigure scenario_figure(const ResultsFolder& results, const std::string& scenario,
                               const std::vector<const ClosedLoopRecord*>& runs) {
  ScenarioFigure f;
  f.scenario = scenario;
  f.torque = runs.front()->objective == "torque";
  std::vector<std::string> full_labels;
  for (const ClosedLoopRecord* run : runs) full_labels.push_back(run->label());
  const std::vector<std::string> labels = short_labels(results, full_labels);
  const double settling_s = resolved_settling(*runs.front());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    f.series.push_back(series_of(*runs[k], labels[k], settling_s));
    const TrajectorySeries& s = f.series.back();
    for (std::size_t i = 1; i < s.pump_speed.size(); ++i) {
      f.varying_disturbances = f.varying_disturbances || s.pump_speed[i] != s.pump_speed[0] ||
                               s.load_torque[i] != s.load_torque[0];
    }
    const double lower_u_M = resolved_number(*runs[k], schema::resolved::kUMBounds, 0);
    if (std::isfinite(lower_u_M)) f.lower_u_M = lower_u_M;
  }
  scale_error_panel(f);
  f.hidden = hidden_series(f.series);
  return f;
}

Rows run_rows(const ResultsFolder& results) {
  Rows rows;
  for (const ClosedLoopRecord& run : results.runs) {
    if (!run.has_summary) continue;
    const record::ClosedLoopSummary& s = run.summary;
    rows.push_back({run.scenario, run.label(), std::to_string(run.seed), run.status, unit_of(run),
                    fmt(s.rms_error), fmt(s.rms_error_settled), fmt(s.max_error_settled),
                    fmt(s.integral_abs_error), fmt(s.negative_criterion_fraction),
                    fmt(s.total_variation_u_M) + " / " + fmt(s.total_variation_u_P),
                    fmt(s.sign_changes_u_M) + " / " + fmt(s.sign_changes_u_P),
                    (s.chatter == 1 ? "yes, " : "no, ") + fmt(s.longest_alternation_steps),
                    fmt(s.estimation_rms_error.omega_M_rad_s),
                    fmt(s.estimation_rms_error.tau_U_Nm)});
  }
  return rows;
}

// The chatter itself: both inputs over 3 s from just before the longest
// alternation, for up to six chattering configurations (nominal runs, the
// lowest seed, in the campaign's order).
void add_chatter(const ResultsFolder& results, ClosedLoopView& view) {
  struct Shown {
    const ClosedLoopRecord* run;
    std::pair<double, int> alternation;  // its start and steps
    std::vector<std::string> same;       // configurations with the very same chatter
  };
  std::vector<Shown> shown;
  for (const ClosedLoopRecord& run : results.runs) {
    if (!run.draw().empty() || run.trajectory.size() == 0 || run.summary.chatter != 1) continue;
    const std::pair alternation{run.summary.longest_alternation_start_s,
                                std::max(run.summary.longest_alternation_steps, 0)};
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
  for (const Shown& s : shown) {
    const ClosedLoopRecord& run = *s.run;
    const Table& t = run.trajectory;
    const auto time = t.numbers(col::kTime), u_M = t.numbers(col::kUM), u_P = t.numbers(col::kUP);
    const auto [start, steps] = s.alternation;
    const double from = std::isfinite(start) ? start - 0.5 : resolved_settling(run);
    ChatterPanel panel;
    panel.title = run.scenario + " / " + run.label() + " seed " + std::to_string(run.seed) + ": " +
                  std::to_string(steps) + " steps alternating";
    for (std::size_t i = 0; i < time.size(); ++i) {
      if (time[i] >= from && time[i] <= from + 3.0) {
        panel.time.push_back(time[i]);
        panel.u_M.push_back(u_M[i]);
        panel.u_P.push_back(u_P[i]);
      }
    }
    if (!s.same.empty()) {
      view.chatter_alike += " On " + run.scenario + ", " + join(s.same, ", ") + " chatter as " +
                            run.label() + " does, step for step.";
    }
    view.chatter.push_back(std::move(panel));
  }
}

// Where eq. 18 is positive, per scenario and configuration (seeds and draws
// pooled): on holds (the reference still), on ramps, and within 1 s of a
// change of operating range (alpha_M leaving or reaching full displacement).
void add_criterion_locations(const ResultsFolder& results, ClosedLoopView& view) {
  struct Counts {
    int steps[3] = {0, 0, 0}, positive[3] = {0, 0, 0};
  };
  std::map<std::pair<std::string, std::string>, Counts> counts;
  std::vector<std::pair<std::string, std::string>> order;
  for (const ClosedLoopRecord& run : results.runs) {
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
    view.criterion_locations.push_back(row);
  }
}

}  // namespace

ClosedLoopView collect_closed_loop(const ResultsFolder& results) {
  ClosedLoopView view;
  for (const std::string& scenario : scenarios_of(results)) {
    const auto runs = figure_runs(results, scenario);
    if (!runs.empty()) view.figures.push_back(scenario_figure(results, scenario, runs));
  }
  view.runs = run_rows(results);
  add_chatter(results, view);
  add_criterion_locations(results, view);
  return view;
}

namespace {

// The figure's series, one per run in each panel, their data blocks
// written into the script.
struct PanelSeries {
  std::vector<std::string> output, error, alpha_M, alpha_P, criterion, pressure, key;
};

PanelSeries panel_series(PlotScript& script, const ScenarioFigure& f) {
  PanelSeries p;
  for (std::size_t k = 0; k < f.series.size(); ++k) {
    const TrajectorySeries& s = f.series[k];
    const std::string name = "run" + std::to_string(k);
    script.data({name,
                 {s.time, s.reference, s.output, s.error, s.alpha_M, s.alpha_P, s.u_M, s.u_P,
                  s.criterion_magnitude, s.criterion_positive, s.pump_speed, s.load_torque,
                  s.pressure_bar}});
    const std::string style = " with lines lw 1.2" + series_style(k);
    const auto column = [&](int n) {  // the key has a panel of its own
      return "$" + name + " using 1:" + std::to_string(n) + style + " notitle";
    };
    p.key.push_back("NaN" + style + title(s.label));
    p.output.push_back(column(3));
    p.error.push_back(column(4));
    p.alpha_M.push_back(column(5));
    p.alpha_P.push_back(column(6));
    p.criterion.push_back(column(9));
    p.pressure.push_back(column(13));
  }
  for (std::size_t k = 0; k < f.series.size(); ++k) {
    p.criterion.push_back("$run" + std::to_string(k) + " using 1:10 with points pt " +
                          std::to_string(1 + k % 13) + " ps 0.6" + series_colour(k) + " notitle");
  }
  p.output.insert(p.output.begin(),
                  "$run0 using 1:2 with lines dt 2 lw 2 lc rgb 'black' title 'reference'");
  // What the eq. 18 markers mean, in the key panel.
  p.key.push_back(
      "NaN with points pt 7 ps 0.6 lc rgb 'gray40' title 'S > 0 (eq. 18 panel): a "
      "marker in the series colour'");
  return p;
}

// Output, error, both displacements with their bounds.
void tracking_panels(PlotScript& script, const ScenarioFigure& f, const PanelSeries& p) {
  const std::string bound = " with lines dt 2 lc rgb 'gray40'";
  script
      .set(std::string("ylabel '") + (f.torque ? "hydraulic torque (N m)" : "omega_M (rad/s)") +
           "'")
      .plot(p.output)
      .set(std::string("ylabel '") + (f.torque ? "error (N m)" : "error (rad/s)") + "'");
  if (f.error_range > 0.0) {
    script.set("yrange [" + fmt(-f.error_range, 4) + ":" + fmt(f.error_range, 4) + "]");
  }
  script.plot(p.error).set("autoscale y").set("ylabel 'alpha_M (-)'");
  script.line("plot " + plot_list(p.alpha_M) + ", \\\n     " + fmt(f.lower_u_M, 6) + bound +
              " title 'bounds of u_M', 1" + bound + " notitle");
  script.set("ylabel 'alpha_P (-)'");
  script.line("plot " + plot_list(p.alpha_P) + ", \\\n     -1" + bound +
              " title 'bounds of u_P', 1" + bound + " notitle");
}

// The stability criterion, the disturbances or the pressure, and the key.
void criterion_and_key_panels(PlotScript& script, const ScenarioFigure& f, const PanelSeries& p) {
  script.set("logscale y")
      .set("format y '10^{%L}'")
      .set("termoption enhanced")
      .set("ylabel '|S| (eq. 18)'")
      .plot(p.criterion)
      .line("unset logscale y")
      .set("format y '%g'")
      .set("termoption noenhanced");
  if (f.varying_disturbances) {
    script.set("ylabel 'pump speed (rad/s)'")
        .set("y2label 'load torque (N m)'")
        .set("y2tics")
        .line(
            "plot $run0 using 1:11 with lines lw 2 lc rgb 'gray30' title 'pump speed', "
            "$run0 using 1:12 axes x1y2 with lines lw 2 dt 3 lc rgb 'gray60' title 'load torque'")
        .line("unset y2tics")
        .line("unset y2label");
  } else {
    script.set("ylabel 'dp (bar)'").plot(p.pressure);
  }
  for (const char* unset : {"border", "tics", "xlabel", "ylabel", "y2tics", "y2label"}) {
    script.line(std::string("unset ") + unset);
  }
  script
      .set("key center center maxrows " +
           std::to_string(std::max<std::size_t>(4, (p.key.size() + 1) / 2)) + " width 2")
      .set("yrange [0:1]")
      .plot(p.key);
}

}  // namespace

void plot_closed_loop(Context& c, const ScenarioFigure& f, int index) {
  PlotScript script({"grid"});
  const PanelSeries panels = panel_series(script, f);
  script.set("multiplot layout 4,2 title " + gnuplot_quote(f.scenario))
      .set("xlabel 't (s)'")
      .set("key top right");
  tracking_panels(script, f, panels);
  criterion_and_key_panels(script, f, panels);
  script.line("unset multiplot");
  add_figure(
      c, "closed_loop_" + std::to_string(index), script.text(), 1100, 1500,
      f.scenario +
          ": reference and output, tracking error, both displacements with the "
          "input bounds, the stability criterion of eq. 18 (magnitude; a marker in the "
          "controller's colour where positive), " +
          (f.varying_disturbances ? "pump speed and load (gray, the same for every controller)."
                                  : "the pressure."));
}

void plot_chatter(Context& c, const ClosedLoopView& view) {
  if (view.chatter.empty()) return;
  const std::size_t rows = (view.chatter.size() + 1) / 2;
  PlotScript script(
      {"grid", "key bottom right", "xlabel 't (s)'", "ylabel 'input (-)'", "yrange [-1.05:1.05]"});
  script.set("multiplot layout " + std::to_string(rows) + ",2");
  for (std::size_t k = 0; k < view.chatter.size(); ++k) {
    const ChatterPanel& panel = view.chatter[k];
    const std::string name = "ch" + std::to_string(k);
    script.data({name, {panel.time, panel.u_M, panel.u_P}})
        .set("title " + gnuplot_quote(panel.title))
        .line("plot $" + name + " using 1:2 with linespoints pt 7 ps 0.4 lw 1.2" + series_style(0) +
              title("u_M") + ", $" + name + " using 1:3 with linespoints pt 5 ps 0.4 lw 1.2" +
              series_style(5) + title("u_P"));
  }
  script.line("unset multiplot");
  add_figure(c, "chatter", script.text(), 1100, 330 * static_cast<int>(rows),
             "Input chatter: both inputs over 3 s from just before the longest alternation, for "
             "the first chattering configurations (u_M in [eps_M, 1], u_P in [-1, 1])." +
                 view.chatter_alike);
}

void write_closed_loop(Context& c, const ClosedLoopView& view) {
  for (std::size_t index = 0; index < view.figures.size(); ++index) {
    const ScenarioFigure& f = view.figures[index];
    plot_closed_loop(c, f, static_cast<int>(index));
    if (!f.hidden.empty()) c.doc.note(f.hidden);
    if (!f.clipped.empty()) {
      c.doc.note("The error panel is scaled for the other series after settling; " + f.clipped +
                 " leaves it.");
    }
  }
  c.doc.subsection("Tracking, criterion, inputs and estimation, every run");
  c.doc.paragraph(
      "Errors in the scenario's unit; IAE in that unit times s. After settling, the inputs' total "
      "variation (sum of |u_k - u_k-1|) and the sign changes of their increments; a run chatters "
      "when increments of at least " +
      fmt(schema::summary::kChatterIncrement) + " alternate in sign for " +
      std::to_string(schema::summary::kChatterSteps) +
      " steps or more (the longest such run, in steps, follows the flag).");
  c.doc.begin_details("Every run (" + std::to_string(view.runs.size()) + " rows)");
  c.doc.table(
      {"scenario", "controller", "seed", "status", "unit", "RMS error", "RMS settled",
       "max error settled", "IAE", "S < 0 fraction", "TV u_M / u_P (-)", "sign changes u_M / u_P",
       "chatter, longest alternation (steps)", "est. omega RMS (rad/s)", "est. tau_U RMS (N m)"},
      view.runs);
  c.doc.end_details();
  plot_chatter(c, view);
  if (view.criterion_locations.empty()) return;
  c.doc.subsection("Where the stability criterion (eq. 18) is positive");
  c.doc.paragraph(
      "The paper reports S < 0 at every step. The share of steps with S > 0 by where they fall: "
      "holds (the reference still), ramps, and within 1 s of a change of operating range "
      "(alpha_M crossing 0.99: the motor leaving or reaching full displacement); seeds and "
      "plant draws pooled.");
  c.doc.table({"scenario", "configuration", "S > 0 on holds", "on ramps", "near a range change",
               "all steps"},
              view.criterion_locations);
}

}  // namespace hst::report::detail
