#include "reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "reports/gnuplot.hpp"
#include "reports/results_folder.hpp"
#include "results/schema.hpp"

namespace hst::report {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

// The paper's Table I: RMS velocity error (rad/s) by discretisation.
const std::map<std::string, double> kPaperTableOne = {
    {"euler", 0.4279}, {"heun", 0.2571}, {"rk4", 0.2219}};

std::string escape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string fmt(double value, int digits = 3) {
  if (!std::isfinite(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string fmt_time(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  if (seconds < 1e-3) return fmt(seconds * 1e6) + " us";
  if (seconds < 1.0) return fmt(seconds * 1e3) + " ms";
  return fmt(seconds) + " s";
}

double number(const Json& value) { return value.is_number() ? value.get<double>() : std::nan(""); }

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n ? sum / n : std::nan("");
}

// The page and its Markdown twin, written side by side.
class Document {
 public:
  void section(const std::string& id, const std::string& title) {
    html_ += "<h2 id=\"" + id + "\">" + escape(title) + "</h2>\n";
    md_ += "\n## " + title + "\n\n";
  }
  void subsection(const std::string& title) {
    html_ += "<h3>" + escape(title) + "</h3>\n";
    md_ += "\n### " + title + "\n\n";
  }
  void paragraph(const std::string& text) {
    html_ += "<p>" + escape(text) + "</p>\n";
    md_ += text + "\n\n";
  }
  void table(const std::vector<std::string>& header, const Rows& rows) {
    html_ += "<table>\n<thead><tr>";
    for (const std::string& h : header) html_ += "<th>" + escape(h) + "</th>";
    html_ += "</tr></thead>\n<tbody>\n";
    md_ += "|";
    for (const std::string& h : header) md_ += " " + h + " |";
    md_ += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md_ += "---|";
    md_ += "\n";
    for (const auto& row : rows) {
      html_ += "<tr>";
      md_ += "|";
      for (const std::string& cell : row) {
        html_ += "<td>" + escape(cell) + "</td>";
        std::string flat = cell;
        std::replace(flat.begin(), flat.end(), '|', '/');
        std::replace(flat.begin(), flat.end(), '\n', ' ');
        md_ += " " + flat + " |";
      }
      html_ += "</tr>\n";
      md_ += "\n";
    }
    html_ += "</tbody>\n</table>\n";
    md_ += "\n";
  }
  void figure(const std::string& svg, const std::string& file, const std::string& caption) {
    html_ += "<figure>" + svg + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
    md_ += "![" + caption + "](" + file + ")\n\n";
    ++figures_;
  }
  void preformatted(const std::string& text) {
    html_ += "<pre>" + escape(text) + "</pre>\n";
    md_ += "```\n" + text + "\n```\n\n";
  }
  void note(const std::string& text) {
    html_ += "<p class=\"note\">" + escape(text) + "</p>\n";
    md_ += "> " + text + "\n\n";
  }
  const std::string& html() const { return html_; }
  const std::string& markdown() const { return md_; }
  int figures() const { return figures_; }

 private:
  std::string html_, md_;
  int figures_ = 0;
};

struct Context {
  const ResultsFolder& results;
  const ReportOptions& options;
  fs::path figure_folder;
  std::string figure_link;  // the folder as the Markdown links it
  Document doc;
};

void add_figure(Context& c, const std::string& name, const std::string& script, int width,
                int height, const std::string& caption) {
  const std::string svg = render_svg(c.figure_folder, name, script, width, height);
  c.doc.figure(svg, c.figure_link + "/" + name + ".svg", caption);
}

double summary_number(const ClosedLoopRecord& run, const char* key) {
  return number(at(at(run.record, schema::key::kSummary), key));
}

std::string summary_text(const ClosedLoopRecord& run, const char* key) {
  return fmt(summary_number(run, key));
}

// A number of the run's resolved block (NaN for a run file without one).
double resolved_number(const ClosedLoopRecord& run, const char* key, std::size_t index = 0) {
  const Json& value = at(at(run.record, schema::key::kResolved), key);
  return number(value.is_array() && index < value.size() ? value[index] : value);
}

std::vector<std::string> scenarios_of(const ResultsFolder& r) {
  std::vector<std::string> names;
  for (const ClosedLoopRecord& run : r.runs) {
    if (std::find(names.begin(), names.end(), run.scenario) == names.end()) {
      names.push_back(run.scenario);
    }
  }
  return names;
}

// ---- 1. Header -------------------------------------------------------------

void header(Context& c) {
  const Json& m = c.results.manifest;
  const Json& p = at(m, "provenance");
  c.doc.section("header", "Campaign");
  std::set<std::string> parameter_sets;
  for (const ClosedLoopRecord& run : c.results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null()) continue;
    parameter_sets.insert("plant " + json_text(at(resolved, schema::resolved::kPlantParameters)));
    parameter_sets.insert("model " + json_text(at(resolved, schema::resolved::kModelParameters)));
  }
  std::string sets;
  for (const std::string& s : parameter_sets) sets += (sets.empty() ? "" : ", ") + s;
  const Json& v = at(p, "versions");
  const Json& machine = at(p, "machine");
  c.doc.table(
      {"", ""},
      {{"campaign", json_text(at(m, "campaign"))},
       {"status", json_text(at(m, "status"))},
       {"date", json_text(at(p, "date"))},
       {"git commit", json_text(at(p, "git_commit"))},
       {"build", json_text(at(p, "build_type")) + ", " + json_text(at(p, "compiler"))},
       {"machine", json_text(at(machine, "cpu_model")) + ", " + json_text(at(machine, "cores")) +
                       " cores, load average " + fmt(number(at(machine, "load_average_1min"))) +
                       " at start, " + fmt(number(at(m, "load_average_at_end"))) + " at end"},
       {"libraries", "Ipopt " + json_text(at(v, "ipopt")) + ", NLopt " + json_text(at(v, "nlopt")) +
                         ", SUNDIALS " + json_text(at(v, "sundials")) + ", Eigen " +
                         json_text(at(v, "eigen"))},
       {"parameter sets", sets.empty() ? "n/a" : sets},
       {"results", c.results.path.string()}});
  c.doc.note(
      "rostock_like is an assumed parameter set: the test rig's values are not published, so the "
      "figures show the method on a plausible HST, not the rig (docs/parameters.md).");
  for (const std::string& note : c.results.notes) c.doc.note(note);
}

// ---- 2. Recommendation -----------------------------------------------------

struct Candidate {
  std::string label;
  double rms_settled, max_error, median_time, p99_time, deadline_s;
  int misses = 0, runs = 0;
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

void recommendation(Context& c) {
  c.doc.section("recommendation", "Recommendation");
  c.doc.paragraph(
      "Per scenario, the solver configurations that meet the accuracy target (RMS tracking error "
      "after settling at most " +
      fmt(c.options.velocity_target) + " rad/s for velocity, " + fmt(c.options.torque_target) +
      " N m for torque) within the time budget (no solve slower "
      "than its deadline: the budget's wall time, else the sampling time), ranked by their "
      "error (to two significant digits), then by their 99th-percentile solve time. Means over "
      "seeds and plant draws (a configuration that a robustness experiment also ran is ranked "
      "over all its runs, nominal and drawn). A configuration with a run that did not end ok (a "
      "failure, or "
      "lost_reference: the "
      "RMS error over a sliding window after settling above a fraction of the reference, see "
      "Failures) does not meet them.");
  for (const std::string& scenario : scenarios_of(c.results)) {
    std::map<std::string, std::vector<const ClosedLoopRecord*>> by_label;
    std::string objective;
    for (const ClosedLoopRecord& run : c.results.runs) {
      if (run.scenario != scenario) continue;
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
        max_error.push_back(summary_number(*run, schema::summary::kMaxError));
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
                      std::to_string(k.misses), k.runs_text(), meets(k) ? "yes" : "no"});
    }
    c.doc.table({"rank", "controller", "RMS error settled", "max error", "median solve",
                 "p99 solve", "deadline misses", "runs", "meets targets"},
                rows);
  }
}

// ---- 3. Closed-loop figures ------------------------------------------------

// One run per controller for the figures: the lowest seed, no sweep variant
// unless the scenario has only variants.
std::vector<const ClosedLoopRecord*> figure_runs(const ResultsFolder& r,
                                                 const std::string& scenario) {
  std::vector<const ClosedLoopRecord*> chosen;
  for (bool variants : {false, true}) {
    std::map<std::string, const ClosedLoopRecord*> best;
    for (const ClosedLoopRecord& run : r.runs) {
      if (run.scenario != scenario || run.trajectory.size() == 0) continue;
      if (!variants && !run.variant.empty()) continue;
      auto [it, inserted] = best.emplace(run.label(), &run);
      if (!inserted && run.seed < it->second->seed) it->second = &run;
    }
    for (const auto& [label, run] : best) chosen.push_back(run);
    if (!chosen.empty()) break;
  }
  return chosen;
}

// A key entry shown as written, also where enhanced text is on (the log
// axes' 10^{n} labels): names hold underscores.
std::string title(const std::string& text) {
  return " title " + gnuplot_quote(text) + " noenhanced";
}

std::string plot_list(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", \\\n     ") + item;
  return out;
}

void closed_loop_figures(Context& c) {
  c.doc.section("closed-loop", "Closed loop");
  int index = 0;
  for (const std::string& scenario : scenarios_of(c.results)) {
    const auto runs = figure_runs(c.results, scenario);
    if (runs.empty()) continue;
    const bool torque = runs.front()->objective == "torque";
    std::string script = "set termoption noenhanced\nset grid\nset key below\n";
    std::vector<std::string> output, error, alpha_M, alpha_P, criterion, criterion_positive,
        pressure;
    double eps_M = 0.0;
    bool varying = false;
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
      const std::string label = title(runs[k]->label());
      const std::string style = " with lines lw 1.2 lc " + std::to_string(k + 1);
      output.push_back("$" + name + " using 1:3" + style + label);
      error.push_back("$" + name + " using 1:4" + style + label);
      alpha_M.push_back("$" + name + " using 1:5" + style + label);
      alpha_P.push_back("$" + name + " using 1:6" + style + label);
      criterion.push_back("$" + name + " using 1:9" + style + label);
      criterion_positive.push_back("$" + name + " using 1:10 with points pt 7 ps 0.4 lc rgb 'red'" +
                                   (k == 0 ? title("S > 0 (criterion not met)") : " notitle"));
      pressure.push_back("$" + name + " using 1:13" + style + label);
      const auto pump = t.numbers(col::kPumpSpeed), load = t.numbers(col::kLoadTorque);
      for (std::size_t i = 1; i < pump.size(); ++i) {
        varying = varying || pump[i] != pump[0] || load[i] != load[0];
      }
      const double lower_u_M = resolved_number(*runs[k], schema::resolved::kUMBounds, 0);
      if (std::isfinite(lower_u_M)) eps_M = lower_u_M;
    }
    const std::string bound = " with lines dt 2 lc rgb 'gray40'";
    script += "set multiplot layout 3,2 title " + gnuplot_quote(scenario) + "\n";
    script += "set xlabel 't (s)'\n";
    script +=
        std::string("set ylabel '") + (torque ? "hydraulic torque (N m)" : "omega_M (rad/s)") +
        "'\nplot $run0 using 1:2 with lines dt 2 lw 2 lc rgb 'black' title 'reference', \\\n     " +
        plot_list(output) + "\n";
    script += std::string("set ylabel '") + (torque ? "error (N m)" : "error (rad/s)") +
              "'\nplot " + plot_list(error) + "\n";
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
          "set y2tics\nplot $run0 using 1:11 with lines lw 1.5 title 'pump speed', "
          "$run0 using 1:12 axes x1y2 with lines lw 1.5 title 'load torque'\n"
          "unset y2tics\nunset y2label\n";
    } else {
      script += "set ylabel 'dp (bar)'\nplot " + plot_list(pressure) + "\n";
    }
    script += "unset multiplot\n";
    add_figure(c, "closed_loop_" + std::to_string(index++), script, 1100, 1150,
               scenario +
                   ": reference and output, tracking error, both displacements with the "
                   "input bounds, the stability criterion of eq. 18 (magnitude; red where "
                   "positive), " +
                   (varying ? "pump speed and load." : "the pressure."));
  }
  // The numbers behind the figures, every run.
  Rows rows;
  for (const ClosedLoopRecord& run : c.results.runs) {
    namespace k = schema::summary;
    if (!run.record.contains(schema::key::kSummary)) continue;
    const Json& e = at(at(run.record, schema::key::kSummary), k::kEstimationRmsError);
    rows.push_back({run.scenario, run.label(), std::to_string(run.seed), run.status,
                    summary_text(run, k::kRmsError), summary_text(run, k::kRmsErrorSettled),
                    summary_text(run, k::kMaxError), summary_text(run, k::kIntegralAbsError),
                    summary_text(run, k::kNegativeCriterionFraction),
                    fmt(number(at(e, k::kEstimatedStates[3]))),
                    fmt(number(at(e, k::kEstimatedStates[5])))});
  }
  c.doc.subsection("Tracking, criterion and estimation, every run");
  c.doc.table({"scenario", "controller", "seed", "status", "RMS error", "RMS settled", "max error",
               "IAE", "S < 0 fraction", "est. omega RMS (rad/s)", "est. tau_U RMS (N m)"},
              rows);
}

// ---- 4. Timing -------------------------------------------------------------

void timing(Context& c) {
  c.doc.section("timing", "Timing");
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
    rows.push_back({controller, std::to_string(n),
                    fmt_time(schema::quantile_of_sorted(values, 0.5)),
                    fmt_time(schema::quantile_of_sorted(values, 0.99)),
                    fmt_time(schema::quantile_of_sorted(values, 1.0))});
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
  c.doc.table({"controller", "steps", "median", "p99", "max"}, rows);

  // Tracking error against time: the lower left is better.
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> points;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (!run.record.contains("summary")) continue;
    points[run.controller].first.push_back(summary_number(run, schema::summary::kSolveTimeMedian));
    points[run.controller].second.push_back(summary_number(run, schema::summary::kRmsErrorSettled));
  }
  std::string pareto =
      "set termoption noenhanced\nset grid\nset key below\nset logscale xy\n"
      "set xlabel 'median solve time per step'\nset format x '%.0s %cs'\n"
      "set ylabel 'RMS tracking error after settling'\n";
  std::vector<std::string> series;
  k = 0;
  for (const auto& [controller, xy] : points) {
    const std::string name = "p" + std::to_string(k);
    pareto += data_block_text({name, {xy.first, xy.second}});
    series.push_back("$" + name + " using 1:2 with points pt " + std::to_string(5 + k % 8) +
                     " ps 1.3" + title(controller));
    ++k;
  }
  pareto += "plot " + plot_list(series) + "\n";
  add_figure(c, "error_vs_time", pareto, 1000, 520,
             "Tracking error against solve time, one point per closed-loop run (the units of the "
             "error are the scenario's: rad/s or N m); the lower left is better.");
}

// ---- Robustness: across plant draws and seeds ------------------------------

// "C_H 0.71, J_V 1.12": the plant/model ratio of each parameter that differs.
std::string parameter_ratios(const ClosedLoopRecord& run) {
  const Json& resolved = at(run.record, schema::key::kResolved);
  const Json& plant = at(resolved, schema::resolved::kPlantParameterValues);
  const Json& model = at(resolved, schema::resolved::kModelParameterValues);
  std::string text;
  if (!plant.is_object()) return "n/a";
  for (const auto& [key, value] : plant.items()) {
    const double ratio = number(value) / number(at(model, key.c_str()));
    if (std::isfinite(ratio) && std::abs(ratio - 1.0) > 1e-9) {
      text += (text.empty() ? "" : ", ") + key + " " + fmt(ratio, 3);
    }
  }
  return text.empty() ? "nominal" : text;
}

std::string with_interval(const Json& row, const std::string& name) {
  const double value = number(at(row, name.c_str()));
  if (!std::isfinite(value)) return "n/a";
  return fmt(value) + " [" + fmt(number(at(row, (name + "_ci_low").c_str()))) + ", " +
         fmt(number(at(row, (name + "_ci_high").c_str()))) + "]";
}

std::string percent_with_interval(const Json& row, const std::string& name) {
  const auto pct = [&](const std::string& key) {
    return fmt(100.0 * number(at(row, key.c_str())), 2) + " %";
  };
  return pct(name) + " [" + pct(name + "_ci_low") + ", " + pct(name + "_ci_high") + "]";
}

void robustness(Context& c) {
  c.doc.section("robustness", "Robustness across plant draws and seeds");
  const Json& summary = at(c.results.robustness, "summary");
  if (!summary.is_array() || summary.empty()) {
    c.doc.paragraph(
        "No experiment in this campaign repeats a configuration over plant draws (draws: K) or "
        "seeds, so there is no spread to show.");
    return;
  }
  c.doc.paragraph(
      "Per experiment and scenario, each configuration over its runs (plant draws x seeds): the "
      "RMS tracking error after settling (rad/s for velocity, N m for torque) with seeded "
      "bootstrap 95 % intervals, the rate of runs that did not end ok (a lost reference "
      "included) and of runs with a deadline miss; the paired comparison of two configurations "
      "on the same draws and seeds; the worst run of each; and the rank correlation (Spearman) "
      "of the error with each drawn parameter's plant/model ratio (docs/results.md).");
  std::map<std::pair<std::string, std::string>, std::vector<const Json*>> groups;
  for (const Json& row : summary) {
    groups[{json_text(at(row, "experiment")), json_text(at(row, "scenario"))}].push_back(&row);
  }
  int index = 0;
  for (const auto& [where, rows] : groups) {
    const auto& [experiment, scenario] = where;
    c.doc.subsection(experiment + " / " + scenario);
    // The runs of each configuration, for the box plot and the worst draws.
    std::map<std::string, std::vector<const ClosedLoopRecord*>> runs_of;
    for (const ClosedLoopRecord& run : c.results.runs) {
      if (run.experiment == experiment && run.scenario == scenario) {
        runs_of[run.configuration()].push_back(&run);
      }
    }
    std::string script =
        "set termoption noenhanced\nset grid ytics\nset style fill solid 0.25 border -1\n"
        "set style boxplot outliers pointtype 7\nset style data boxplot\nset boxwidth 0.5\n"
        "set xtics rotate by -20 nomirror\n";
    const bool torque = !runs_of.empty() && !runs_of.begin()->second.empty() &&
                        runs_of.begin()->second.front()->objective == "torque";
    script +=
        std::string("set ylabel 'RMS error after settling (") + (torque ? "N m" : "rad/s") + ")'\n";
    std::string xtics, plots;
    Rows table, worst;
    int x = 0;
    for (const Json* row : rows) {
      const std::string configuration = json_text(at(*row, "configuration"));
      table.push_back(
          {configuration, json_text(at(*row, "runs")), json_text(at(*row, "draws")),
           json_text(at(*row, "seeds")), with_interval(*row, "rms_settled_mean"),
           with_interval(*row, "rms_settled_median"), with_interval(*row, "rms_settled_p95"),
           fmt(number(at(*row, "rms_settled_worst"))), percent_with_interval(*row, "failure_rate"),
           percent_with_interval(*row, "deadline_miss_rate")});
      std::vector<double> values;
      const ClosedLoopRecord* worst_run = nullptr;
      for (const ClosedLoopRecord* run : runs_of[configuration]) {
        const double rms = summary_number(*run, schema::summary::kRmsErrorSettled);
        if (!std::isfinite(rms)) continue;
        values.push_back(rms);
        if (!worst_run || rms > summary_number(*worst_run, schema::summary::kRmsErrorSettled)) {
          worst_run = run;
        }
      }
      if (worst_run) {
        worst.push_back({configuration, worst_run->draw().empty() ? "-" : worst_run->draw(),
                         std::to_string(worst_run->seed),
                         summary_text(*worst_run, schema::summary::kRmsErrorSettled),
                         worst_run->status, json_text(at(worst_run->record, "id")),
                         parameter_ratios(*worst_run)});
      }
      if (values.empty()) continue;
      ++x;
      const std::string name = "box" + std::to_string(index) + "_" + std::to_string(x);
      script += data_block_text({name, {values}});
      xtics +=
          (xtics.empty() ? "" : ", ") + std::string("'") + configuration + "' " + std::to_string(x);
      plots += (plots.empty() ? "" : ", ") + std::string("$") + name + " using (" +
               std::to_string(x) + "):1 notitle";
    }
    if (x > 0) {
      script += "set xrange [0.5:" + std::to_string(x) + ".5]\nset xtics (" + xtics + ")\nplot " +
                plots + "\n";
      add_figure(c, "robustness_" + std::to_string(index), script, 1000, 480,
                 experiment + " / " + scenario +
                     ": RMS tracking error after settling across plant draws and seeds, one box "
                     "per configuration (median, quartiles, whiskers at 1.5 IQR, outliers as "
                     "points).");
    }
    ++index;
    c.doc.table({"configuration", "runs", "draws", "seeds", "mean [95 % CI]", "median [95 % CI]",
                 "p95 [95 % CI]", "worst", "not ok [95 % CI]", "deadline misses [95 % CI]"},
                table);

    Rows pairs;
    for (const Json& row : at(c.results.robustness, "pairs")) {
      if (json_text(at(row, "experiment")) != experiment ||
          json_text(at(row, "scenario")) != scenario) {
        continue;
      }
      pairs.push_back({json_text(at(row, "configuration_a")), json_text(at(row, "configuration_b")),
                       json_text(at(row, "pairs")),
                       fmt(100.0 * number(at(row, "a_better_fraction")), 3) + " %",
                       with_interval(row, "mean_difference"),
                       at(row, "distinguishable") == true ? "yes" : "no"});
    }
    if (!pairs.empty()) {
      c.doc.table({"a", "b", "pairs (same draw and seed)", "a better", "mean of a - b [95 % CI]",
                   "told apart at 95 %"},
                  pairs);
    }
    c.doc.table({"configuration", "worst draw", "seed", "RMS settled", "status", "run",
                 "plant / model parameters"},
                worst);

    std::map<std::string, std::vector<std::pair<double, std::string>>> ranking;
    for (const Json& row : at(c.results.robustness, "sensitivity")) {
      if (json_text(at(row, "experiment")) != experiment ||
          json_text(at(row, "scenario")) != scenario) {
        continue;
      }
      ranking[json_text(at(row, "configuration"))].emplace_back(number(at(row, "spearman_rho")),
                                                                json_text(at(row, "parameter")));
    }
    Rows sensitivity;
    for (auto& [configuration, rhos] : ranking) {
      std::sort(rhos.begin(), rhos.end(),
                [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
      std::string text;
      for (const auto& [rho, parameter] : rhos) {
        text += (text.empty() ? "" : ", ") + parameter + " " + fmt(rho, 2);
      }
      sensitivity.push_back({configuration, text});
    }
    if (!sensitivity.empty()) {
      c.doc.table({"configuration", "Spearman rho of the error with plant/model, strongest first"},
                  sensitivity);
    }
  }
}

// ---- 5. Open loop ----------------------------------------------------------

void open_loop(Context& c) {
  c.doc.section("open-loop", "Open loop");
  const Table& s = c.results.open_loop_summary;
  if (s.size() == 0) {
    c.doc.paragraph("This campaign has no open-loop problem sets.");
    return;
  }
  c.doc.paragraph(
      "Every solver configuration on every instance of each problem set, from a cold start (no "
      "initial guess) and warm (the guess the harvesting controller was given). Success: status "
      "success and relative suboptimality against the best known cost within the profile's "
      "tolerance (high 1e-9, medium 1e-6, low 1e-3). Shifted geometric mean of the median solve "
      "time, with failures counted as a whole sampling time and a shift of 1e-4 of the sampling "
      "time.");
  namespace col = schema::open_loop;
  const auto set = s.texts(col::kProblemSet), start = s.texts(col::kStart),
             profile = s.texts(col::kProfile), controller = s.texts(col::kController);
  const auto rate = s.numbers(col::kSuccessRate), sgm = s.numbers(col::kShiftedGeometricMean),
             instances = s.numbers(col::kInstances);
  std::map<std::vector<std::string>, std::map<std::string, std::pair<double, double>>> table;
  for (std::size_t i = 0; i < s.size(); ++i) {
    table[{set[i], start[i], controller[i], fmt(instances[i])}][profile[i]] = {rate[i], sgm[i]};
  }
  Rows success, speed;
  for (const auto& [key, by_profile] : table) {
    std::vector<std::string> a = key, b = key;
    for (const schema::ToleranceProfile& p : schema::kToleranceProfiles) {
      const auto it = by_profile.find(p.name);
      a.push_back(it == by_profile.end() ? "n/a" : fmt(100.0 * it->second.first) + " %");
      b.push_back(it == by_profile.end() ? "n/a" : fmt_time(it->second.second));
    }
    success.push_back(a);
    speed.push_back(b);
  }
  c.doc.subsection("Success rate per tolerance profile");
  c.doc.table({"problem set", "start", "controller", "instances", "high", "medium", "low"},
              success);
  c.doc.subsection("Shifted geometric mean of solve time");
  c.doc.table({"problem set", "start", "controller", "instances", "high", "medium", "low"}, speed);

  // Claims of convergence and what the framework's check made of them
  // (qpbenchmark's correct rate), and the results above the best known cost.
  const auto claimed = s.numbers(col::kClaimed), verified = s.numbers(col::kVerified),
             correct = s.numbers(col::kCorrectRate), minima = s.numbers(col::kLocalMinima),
             premature = s.numbers(col::kPrematureStops);
  Rows claims;
  for (std::size_t i = 0; i < s.size() && !claimed.empty(); ++i) {
    if (profile[i] != schema::kShownProfile) continue;  // the same in every profile
    claims.push_back({set[i], start[i], controller[i], fmt(instances[i]), fmt(claimed[i]),
                      fmt(verified[i]),
                      std::isfinite(correct[i]) ? fmt(100.0 * correct[i]) + " %" : "n/a",
                      fmt(minima[i]), fmt(premature[i])});
  }
  if (!claims.empty()) {
    c.doc.subsection("Verified convergence");
    c.doc.paragraph(
        "A claim of convergence stands when no step along the projected-gradient or the "
        "projected Newton arc from the returned point lowers J by more than 1e-9 |J| "
        "(docs/solvers.md); a refuted claim is the status not_converged. Results above the best "
        "known cost (by more than 1e-8) are local minima when a local solve from them finds "
        "nothing lower, else premature stops.");
    c.doc.table({"problem set", "start", "controller", "instances", "claimed converged", "verified",
                 "correct rate", "local minima", "premature stops"},
                claims);
  }

  // Dolan-More: the fraction of instances solved within tau times the best.
  const Table& p = c.results.performance_ratios;
  const auto p_set = p.texts(col::kProblemSet), p_start = p.texts(col::kStart),
             p_profile = p.texts(col::kProfile), p_controller = p.texts(col::kController);
  const auto ratio = p.numbers(col::kRatio);
  std::map<std::string, std::map<std::string, std::vector<double>>> curves;  // panel -> controller
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p_profile[i] != schema::kShownProfile) continue;
    curves[p_set[i] + " (" + p_start[i] + " start)"][p_controller[i]].push_back(ratio[i]);
  }
  if (curves.empty()) return;
  std::string script =
      "set termoption noenhanced\nset grid\nset key bottom right\n"
      "set logscale x 2\nset xlabel 'tau (time / best time)'\n"
      "set ylabel 'fraction of instances'\nset yrange [0:1.02]\n"
      "set multiplot layout 1," +
      std::to_string(curves.size()) + "\n";
  int k = 0;
  for (const auto& [panel, by_controller] : curves) {
    std::vector<std::string> series;
    double tau_max = 2.0;
    for (const auto& [controller, values] : by_controller) {
      std::vector<double> solved;
      for (double v : values) {
        if (std::isfinite(v)) solved.push_back(v);
      }
      std::sort(solved.begin(), solved.end());
      if (!solved.empty()) tau_max = std::max(tau_max, solved.back() * 1.5);
      std::vector<double> x{1.0}, y{0.0};
      for (std::size_t i = 0; i < solved.size(); ++i) {
        x.push_back(solved[i]);
        y.push_back(static_cast<double>(i + 1) / values.size());
      }
      const std::string name = "pp" + std::to_string(k++);
      script += data_block_text({name, {x, y}});
      series.push_back("$" + name + " using 1:2 with steps lw 1.5" + title(controller));
    }
    script += "set xrange [1:" + fmt(tau_max, 6) + "]\nset title " + gnuplot_quote(panel) +
              "\nplot " + plot_list(series) + "\n";
  }
  script += "unset multiplot\n";
  add_figure(c, "performance_profiles", script, 1100, 520,
             "Dolan-More performance profiles, medium profile (suboptimality within 1e-6): the "
             "fraction of instances each controller solves within tau times the fastest "
             "successful controller's time.");
}

// ---- 6. Table I --------------------------------------------------------------

// The variant label without its discretisation field: runs that differ only
// in the prediction model share a row.
std::string without_discretisation(const std::string& variant) {
  std::string kept;
  std::size_t begin = 0;
  while (begin <= variant.size()) {
    const std::size_t end = std::min(variant.find(',', begin), variant.size());
    const std::string part = variant.substr(begin, end - begin);
    if (!part.empty() && part.rfind("discretisation=", 0) != 0) {
      kept += (kept.empty() ? "" : ",") + part;
    }
    begin = end + 1;
  }
  return kept;
}

void table_one(Context& c) {
  c.doc.section("table-i", "Table I: discretisation of the prediction model");
  // An experiment enters the table when its velocity runs use more than one
  // discretisation (by a sweep, or by controllers that fix their own).
  std::map<std::string, std::set<std::string>> methods_of;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.objective == "velocity" && !run.discretisation.empty()) {
      methods_of[run.experiment].insert(run.discretisation);
    }
  }
  // (experiment, scenario, controller [other sweep fields]) -> discretisation -> RMS errors
  std::map<std::vector<std::string>, std::map<std::string, std::vector<double>>> whole, settled;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.objective != "velocity" || methods_of[run.experiment].size() < 2) continue;
    const std::string rest = without_discretisation(run.variant);
    const std::vector<std::string> key{
        run.experiment, run.scenario,
        rest.empty() ? run.controller : run.controller + " [" + rest + "]"};
    whole[key][run.discretisation].push_back(summary_number(run, schema::summary::kRmsError));
    settled[key][run.discretisation].push_back(
        summary_number(run, schema::summary::kRmsErrorSettled));
  }
  if (whole.empty()) {
    c.doc.paragraph(
        "This campaign has no experiment that runs a velocity scenario with more than one "
        "discretisation of the prediction model.");
    return;
  }
  c.doc.paragraph(
      "RMS velocity tracking error (rad/s) over the whole run and after settling, means over "
      "seeds, with the controller's prediction model (and the estimator's) discretised by Euler, "
      "Euler-Heun and RK4, beside the paper's Table I. The paper's values come from its own "
      "parameters and reference, so compare the ordering, not the figures.");
  Rows rows{{"paper (Dang and Aschemann, Table I)", "", "", fmt(kPaperTableOne.at("euler"), 4),
             fmt(kPaperTableOne.at("heun"), 4), fmt(kPaperTableOne.at("rk4"), 4), "", "", ""}};
  for (const auto& [key, by_method] : whole) {
    std::vector<std::string> row{key[2], key[1], key[0]};
    for (const char* m : {"euler", "heun", "rk4"}) {
      row.push_back(by_method.count(m) ? fmt(mean(by_method.at(m)), 4) : "n/a");
    }
    for (const char* m : {"euler", "heun", "rk4"}) {
      row.push_back(settled[key].count(m) ? fmt(mean(settled[key].at(m)), 4) : "n/a");
    }
    rows.push_back(row);
  }
  c.doc.table({"controller", "scenario", "experiment", "Euler", "Euler-Heun", "RK4",
               "Euler settled", "Euler-Heun settled", "RK4 settled"},
              rows);
}

// ---- 7. Failures -------------------------------------------------------------

void failures(Context& c) {
  c.doc.section("failures", "Failures");
  Rows runs, steps;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.status != schema::status::kOk) {
      runs.push_back({json_text(at(run.record, "id")), run.scenario, run.label(),
                      std::to_string(run.seed), run.status, json_text(at(run.record, "message"))});
    }
    const Json& failures = at(run.record, "solver_failures");
    const long long failed = failures.is_number_integer() ? failures.get<long long>() : 0;
    if (failed > 0) {
      std::map<std::string, int> statuses;
      for (const std::string& s : run.trajectory.texts("solve_status")) {
        if (s != schema::status::kConverged && s != schema::status::kCompleted) ++statuses[s];
      }
      std::string counts;
      for (const auto& [s, n] : statuses)
        counts += (counts.empty() ? "" : ", ") + s + " " + std::to_string(n);
      steps.push_back({run.scenario, run.label(), std::to_string(run.seed), std::to_string(failed),
                       counts, json_text(at(run.record, "first_solver_failure"))});
    }
  }
  for (const Json& ol : c.results.open_loop_runs) {
    if (json_text(at(ol, schema::key::kStatus)) != schema::status::kOk) {
      runs.push_back({json_text(at(ol, "id")),
                      "open loop: " + json_text(at(at(ol, "definition"), "problem_set")),
                      json_text(at(at(at(ol, "definition"), "controller"), "name")), "",
                      json_text(at(ol, "status")), json_text(at(ol, "message"))});
    }
  }
  if (runs.empty()) {
    c.doc.paragraph("Every run finished with status ok.");
  } else {
    c.doc.subsection("Runs that did not finish ok");
    c.doc.table({"id", "scenario", "controller", "seed", "status", "message"}, runs);
  }
  if (!steps.empty()) {
    c.doc.subsection("Closed-loop steps whose solve was not a success");
    c.doc.paragraph(
        "The controller applied the solver's returned point where it was finite, "
        "otherwise it held the previous input.");
    c.doc.table({"scenario", "controller", "seed", "steps", "statuses", "first failure"}, steps);
  }
  std::map<std::pair<std::string, std::string>, int> instance_failures;
  for (const Json& ol : c.results.open_loop_runs) {
    for (const Json& row : at(ol, "instances")) {
      if (at(row, "success") != true) {
        ++instance_failures[{json_text(at(at(at(ol, "definition"), "controller"), "name")),
                             json_text(at(row, "status"))}];
      }
    }
  }
  if (!instance_failures.empty()) {
    Rows rows;
    for (const auto& [key, n] : instance_failures) {
      rows.push_back({key.first, key.second, std::to_string(n)});
    }
    c.doc.subsection("Open-loop solves whose status was not a success");
    c.doc.table({"controller", "status", "solves"}, rows);
  }
}

// ---- 8. Configuration --------------------------------------------------------

void configuration(Context& c) {
  c.doc.section("configuration", "Configuration");
  c.doc.paragraph(
      "The campaign file as it was read, and the run definitions that the run ids "
      "hash, are in the manifest; the file:");
  const Json& config = at(c.results.manifest, "config");
  c.doc.preformatted(config.contains("source") ? at(config, "source").dump(2) : "n/a");
}

const char* kStyle =
    R"(body { font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1160px; color: #222; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; }
figure { margin: 1em 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.8em; }
.note { background: #fff8dc; padding: 0.5em 1em; border-left: 4px solid #e0b000; }
nav a { margin-right: 1em; })";

}  // namespace

// Throws std::runtime_error when the file cannot be written whole.
void write_text_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

ReportOutcome write_report(const fs::path& results, const ReportOptions& options) {
  if (options.html.empty()) throw std::runtime_error("no HTML file named");
  if (fs::is_directory(options.html)) {
    throw std::runtime_error(options.html.string() + ": is a folder; name the HTML file");
  }
  for (const double target : {options.velocity_target, options.torque_target}) {
    if (!(target > 0.0 && std::isfinite(target))) {
      throw std::runtime_error("the accuracy targets must be positive and finite");
    }
  }
  const ResultsFolder folder = read_results_folder(results);
  ReportOutcome outcome;
  outcome.html = options.html;
  outcome.markdown = fs::path(options.html).replace_extension(".md");
  const std::string stem = fs::path(options.html).stem().string();
  Context c{folder,
            options,
            fs::absolute(options.html).parent_path() / (stem + "_files"),
            stem + "_files",
            {}};
  header(c);
  recommendation(c);
  robustness(c);
  closed_loop_figures(c);
  timing(c);
  open_loop(c);
  table_one(c);
  failures(c);
  configuration(c);

  const std::string title = "hstbench report: " + json_text(at(folder.manifest, "campaign"));
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      escape(title) + "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n<h1>" +
      escape(title) + "</h1>\n<nav>";
  for (const auto& [id, name] :
       std::vector<std::pair<std::string, std::string>>{{"recommendation", "Recommendation"},
                                                        {"closed-loop", "Closed loop"},
                                                        {"timing", "Timing"},
                                                        {"open-loop", "Open loop"},
                                                        {"table-i", "Table I"},
                                                        {"failures", "Failures"},
                                                        {"configuration", "Configuration"}}) {
    html += "<a href=\"#" + id + "\">" + name + "</a>";
  }
  html += "</nav>\n" + c.doc.html() + "</body>\n</html>\n";
  write_text_file(outcome.html, html);
  write_text_file(outcome.markdown, "# " + title + "\n" + c.doc.markdown());
  outcome.figures = c.doc.figures();
  return outcome;
}

}  // namespace hst::report
