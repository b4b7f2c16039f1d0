#include "reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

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

// The scenario's settling time as the run's definition has it (0 if none).
double resolved_settling(const ClosedLoopRecord& run) {
  const double t =
      number(at(at(at(run.record, schema::key::kDefinition), "scenario"), "settling_time_s"));
  return std::isfinite(t) ? t : 0.0;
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

// The tracked output's unit in a scenario: rad/s, or N m for torque.
std::string unit_of(const ResultsFolder& r, const std::string& scenario) {
  for (const ClosedLoopRecord& run : r.runs) {
    if (run.scenario == scenario) return run.objective == "torque" ? "N m" : "rad/s";
  }
  return "rad/s";
}

// ---- Plot helpers ---------------------------------------------------------

// A key entry shown as written, also where enhanced text is on (the log
// axes' 10^{n} labels): names hold underscores.
std::string title(const std::string& text) {
  return " title " + gnuplot_quote(text) + " noenhanced";
}

// Series k's line: 16 distinct colours (Okabe-Ito, then Tol's), and a dash
// pattern that changes every four series, so that neighbours differ twice.
std::string series_colour(std::size_t k) {
  static constexpr const char* kColours[] = {
      "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#000000", "#999933",
      "#882255", "#44AA99", "#117733", "#AA4499", "#332288", "#DDCC77", "#661100", "#6699CC"};
  return std::string(" lc rgb '") + kColours[k % 16] + "'";
}
std::string series_style(std::size_t k) {
  return series_colour(k) + " dt " + std::to_string(1 + (k / 4) % 4);
}

std::string plot_list(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", \\\n     ") + item;
  return out;
}

// ---- 2. Accuracy against compute ------------------------------------------

// The run's iteration limit: its solver's own option (registry's
// iteration_option), else the budget's; "" when neither is recorded.
std::string iteration_limit(const ClosedLoopRecord& run) {
  const Json& options =
      at(at(at(run.record, schema::key::kResolved), schema::resolved::kSolver), "options");
  for (const char* key : {"sweeps", "max_iterations", "maxeval", "max_num_iterations"}) {
    if (options.is_object() && options.contains(key)) return json_text(options[key]);
  }
  return "";
}

// The variant label without `field=...`. Parts are split at the commas
// outside the braces and brackets of a list or mapping value (compact JSON).
std::string without_field(const std::string& variant, const std::string& field) {
  std::string kept, part;
  int depth = 0;
  for (std::size_t i = 0; i <= variant.size(); ++i) {
    const char ch = i < variant.size() ? variant[i] : ',';
    if (ch == ',' && depth == 0) {
      if (!part.empty() && part.rfind(field + "=", 0) != 0) {
        kept += (kept.empty() ? "" : ",") + part;
      }
      part.clear();
      continue;
    }
    depth += (ch == '{' || ch == '[') - (ch == '}' || ch == ']');
    part += ch;
  }
  return kept;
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
// Plant draws are left out.
void accuracy_figure(Context& c, const std::string& scenario, int figure) {
  std::map<std::string, std::map<std::string, std::vector<const ClosedLoopRecord*>>> families;
  std::vector<std::string> family_order;
  std::string objective;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.scenario != scenario || !run.draw().empty() ||
        !run.record.contains(schema::key::kSummary)) {
      continue;
    }
    const std::string rest = without_field(run.variant, "iterations");
    const std::string family = rest.empty() ? run.controller : run.controller + " [" + rest + "]";
    if (!families.count(family)) family_order.push_back(family);
    families[family][iteration_limit(run)].push_back(&run);
    objective = run.objective;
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
  const std::string unit = objective == "torque" ? "N m" : "rad/s";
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
    accuracy_figure(c, scenario, figure++);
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
    const std::string unit = objective == "torque" ? " (N m)" : " (rad/s)";
    c.doc.table({"rank", "controller", "RMS error settled" + unit, "max error settled" + unit,
                 "median solve", "p99 solve", "deadline misses", "runs", "runs that chatter",
                 "meets targets"},
                rows);
  }
}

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
    note += (note.empty() ? "" : " ") + std::string("Drawn but hidden under ") + runs[k]->label() +
            "'s output (largest difference in brackets): " + names + ".";
  }
  return note;
}

// `item` in a ", "-separated list.
bool has_item(const std::string& list, const std::string& item) {
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(", ", begin), list.size());
    if (list.compare(begin, end - begin, item) == 0) return true;
    begin = end + 2;
  }
  return false;
}

// Where an input's longest alternation (schema.hpp's chatter rule) starts
// after `from_s`, and its length in steps.
std::pair<double, int> longest_alternation(const std::vector<double>& time,
                                           const std::vector<double>& u, double from_s) {
  double start = std::nan(""), run_start = std::nan("");
  int longest = 0, length = 0, previous_sign = 0;
  for (std::size_t k = 1; k < u.size() && k < time.size(); ++k) {
    if (time[k - 1] < from_s) continue;
    const double increment = u[k] - u[k - 1];
    if (std::abs(increment) < schema::summary::kChatterIncrement) {
      length = previous_sign = 0;
      continue;
    }
    const int sign = increment > 0.0 ? 1 : -1;
    if (sign == -previous_sign) {
      ++length;
    } else {
      length = 1;
      run_start = time[k - 1];
    }
    previous_sign = sign;
    if (length > longest) longest = length, start = run_start;
  }
  return {start, longest};
}

// The chatter itself: both inputs over 3 s from just before the longest
// alternation, for up to six chattering configurations (nominal runs, the
// lowest seed, in the campaign's order).
void chatter_figure(Context& c) {
  struct Shown {
    const ClosedLoopRecord* run;
    std::pair<double, int> alternation;  // its start and steps
    std::string same;                    // configurations with the very same chatter
  };
  std::vector<Shown> shown;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (!run.draw().empty() || run.trajectory.size() == 0 ||
        summary_number(run, schema::summary::kChatter) != 1.0) {
      continue;
    }
    namespace col = schema::trajectory;
    const auto time = run.trajectory.numbers(col::kTime);
    const double settling = resolved_settling(run);
    const auto m = longest_alternation(time, run.trajectory.numbers(col::kUM), settling);
    const auto p = longest_alternation(time, run.trajectory.numbers(col::kUP), settling);
    const auto alternation = m.second >= p.second ? m : p;
    const auto same = std::find_if(shown.begin(), shown.end(), [&](const Shown& other) {
      return other.run->scenario == run.scenario &&
             (other.run->label() == run.label() || other.alternation == alternation);
    });
    if (same == shown.end()) {
      if (shown.size() < 6) shown.push_back({&run, alternation, ""});
    } else if (same->run->label() != run.label() && !has_item(same->same, run.label())) {
      same->same += (same->same.empty() ? "" : ", ") + run.label();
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
      alike += " On " + run.scenario + ", " + shown[k].same + " chatter as " + run.label() +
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
      row.push_back(n.steps[where] ? fmt(100.0 * n.positive[where] / n.steps[where], 2) + " % of " +
                                         std::to_string(n.steps[where])
                                   : "-");
      steps += n.steps[where];
      positive += n.positive[where];
    }
    row.push_back(steps ? fmt(100.0 * positive / steps, 2) + " %" : "-");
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

void closed_loop_figures(Context& c) {
  c.doc.section("closed-loop", "Closed loop");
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
      key.push_back("NaN" + style + title(runs[k]->label()));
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
        {run.scenario, run.label(), std::to_string(run.seed), run.status,
         run.objective == "torque" ? "N m" : "rad/s", summary_text(run, k::kRmsError),
         summary_text(run, k::kRmsErrorSettled), summary_text(run, k::kMaxErrorSettled),
         summary_text(run, k::kIntegralAbsError), summary_text(run, k::kNegativeCriterionFraction),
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
  c.doc.table(
      {"scenario", "controller", "seed", "status", "unit", "RMS error", "RMS settled",
       "max error settled", "IAE", "S < 0 fraction", "TV u_M / u_P (-)", "sign changes u_M / u_P",
       "chatter, longest alternation (steps)", "est. omega RMS (rad/s)", "est. tau_U RMS (N m)"},
      rows);
  chatter_figure(c);
  criterion_locations(c);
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
    const std::string unit = " (" + unit_of(c.results, scenario) + ")";
    c.doc.table({"configuration", "runs", "draws", "seeds", "mean" + unit + " [95 % CI]",
                 "median" + unit + " [95 % CI]", "p95" + unit + " [95 % CI]", "worst" + unit,
                 "not ok [95 % CI]", "deadline misses [95 % CI]"},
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
      c.doc.table({"a", "b", "pairs (same draw and seed)", "a better",
                   "mean of a - b" + unit + " [95 % CI]", "told apart at 95 %"},
                  pairs);
    }
    c.doc.table({"configuration", "worst draw", "seed", "RMS settled" + unit, "status", "run",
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

// A shifted geometric mean that counts failures at the penalty (a whole
// sampling time) is not a time alone: say how many entered it so.
std::string time_with_penalties(const std::pair<double, double>& rate_and_mean,
                                const std::string& instances) {
  const auto [rate, time] = rate_and_mean;
  const double n = std::strtod(instances.c_str(), nullptr);
  const double failed = std::round(n * (1.0 - rate));
  if (!(n > 0.0) || !(failed > 0.0)) return fmt_time(time);
  if (failed >= n) return "none solved (all at the penalty)";
  return fmt_time(time) + " (" + fmt(failed) + " of " + fmt(n) + " at the penalty)";
}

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
      b.push_back(it == by_profile.end() ? "n/a" : time_with_penalties(it->second, key[3]));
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
      "set termoption noenhanced\nset grid\nset key below\n"
      "set logscale x 2\nset xlabel 'tau (time / best time)'\n"
      "set ylabel 'fraction of instances'\nset yrange [0:1.02]\n"
      "set multiplot layout 1," +
      std::to_string(curves.size()) + "\n";
  // One x-range for every panel, starting left of tau = 1 so that the best
  // solver's curve is not drawn on the frame.
  double tau_max = 2.0;
  for (const auto& [panel, by_controller] : curves) {
    for (const auto& [controller, values] : by_controller) {
      for (double v : values) {
        if (std::isfinite(v)) tau_max = std::max(tau_max, v * 1.5);
      }
    }
  }
  script += "set xrange [0.9:" + fmt(tau_max, 6) + "]\n";
  int k = 0;
  for (const auto& [panel, by_controller] : curves) {
    std::vector<std::string> series;
    std::size_t index = 0;
    for (const auto& [controller, values] : by_controller) {
      std::vector<double> solved;
      for (double v : values) {
        if (std::isfinite(v)) solved.push_back(v);
      }
      std::sort(solved.begin(), solved.end());
      std::vector<double> x{1.0}, y{0.0};
      for (std::size_t i = 0; i < solved.size(); ++i) {
        x.push_back(solved[i]);
        y.push_back(static_cast<double>(i + 1) / values.size());
      }
      const std::string name = "pp" + std::to_string(k++);
      script += data_block_text({name, {x, y}});
      series.push_back("$" + name + " using 1:2 with steps lw 1.5" + series_style(index++) +
                       title(solved.empty() ? controller + " (solved none)" : controller));
    }
    script += "set title " + gnuplot_quote(panel) + "\nplot " + plot_list(series) + "\n";
  }
  script += "unset multiplot\n";
  add_figure(c, "performance_profiles", script, 1100, 520,
             "Dolan-More performance profiles, medium profile (suboptimality within 1e-6): the "
             "fraction of instances each controller solves within tau times the fastest "
             "successful controller's time.");
}

// ---- 6. Table I --------------------------------------------------------------

// Mean and the half-width of its 95 % Student t interval ("n/a" for one value).
std::string mean_and_interval(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return "n/a";
  const double m = mean(finite);
  if (finite.size() < 2) return fmt(m, 4);
  static constexpr double kT975[] = {12.71, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                     2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                     2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                     2.060, 2.056, 2.052, 2.048, 2.045};
  double squares = 0.0;
  for (double v : finite) squares += (v - m) * (v - m);
  const std::size_t dof = finite.size() - 1;
  const double t = dof <= std::size(kT975) ? kT975[dof - 1] : 1.96;
  const double half = t * std::sqrt(squares / dof / finite.size());
  // Equal runs (no sensor noise: the seed changes nothing) differ by rounding only.
  return fmt(m, 4) + " +- " + (half <= 1e-12 * std::abs(m) ? "0" : fmt(half, 2));
}

std::string ratio_text(const std::map<std::string, std::vector<double>>& by_method,
                       const char* method) {
  if (!by_method.count(method) || !by_method.count("heun")) return "n/a";
  return fmt(mean(by_method.at(method)) / mean(by_method.at("heun")), 3);
}

// The Table I ratios against the stiffness of the pressure/speed mode: a
// scenario's velocity runs of one controller that vary both the model's
// natural frequency (C_H, J_V) and the discretisation.
void stiffness(Context& c) {
  // (scenario, controller) -> omega_n Ts -> discretisation -> RMS errors, over
  // experiments: a stiffness sweep takes its nominal rig from Table I's runs.
  using ByMethod = std::map<std::string, std::vector<double>>;
  std::map<std::vector<std::string>, std::map<double, ByMethod>> studies;
  std::map<std::vector<std::string>, int> not_ok;
  std::map<std::vector<std::string>, double> sampling_time;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.objective != "velocity" || run.discretisation.empty() || !run.draw().empty()) continue;
    const double omega_n = resolved_number(run, schema::resolved::kModelNaturalFrequency);
    const double Ts = resolved_number(run, schema::resolved::kSamplingTime);
    if (!std::isfinite(omega_n * Ts)) continue;
    const std::string rest =
        without_field(without_field(run.variant, "discretisation"), "parameter_set");
    const std::vector<std::string> key{
        run.scenario, rest.empty() ? run.controller : run.controller + " [" + rest + "]"};
    studies[key][std::stod(fmt(omega_n * Ts, 3))][run.discretisation].push_back(
        summary_number(run, schema::summary::kRmsError));
    not_ok[key] += run.status != schema::status::kOk;
    sampling_time[key] = Ts;
  }
  std::erase_if(studies, [](const auto& study) {
    std::set<std::string> methods;
    for (const auto& [x, by_method] : study.second) {
      for (const auto& [m, values] : by_method) methods.insert(m);
    }
    return study.second.size() < 2 || methods.size() < 2;
  });
  if (studies.empty()) return;
  const double paper_euler = kPaperTableOne.at("euler") / kPaperTableOne.at("heun");
  const double paper_rk4 = kPaperTableOne.at("rk4") / kPaperTableOne.at("heun");
  c.doc.subsection("Stiffness: the ratios against omega_n Ts");
  c.doc.paragraph(
      "The same study on rigs of different hydraulic stiffness: C_H and J_V of plant and model "
      "scaled together move the natural frequency omega_n of the pressure/speed mode "
      "(core/parameters.hpp). One explicit Euler step amplifies a lightly damped mode once "
      "omega_n Ts is large enough, Euler-Heun and RK4 much later, so the ratios of Table I depend "
      "on the rig. Whole-run RMS error (rad/s), mean +- 95 % interval over seeds; the dashed "
      "lines are the paper's ratios (Euler / Heun " +
      fmt(paper_euler, 3) + ", RK4 / Heun " + fmt(paper_rk4, 3) + ").");
  int figure = 0;
  for (const auto& [key, by_stiffness] : studies) {
    std::vector<double> x, euler, heun, rk4, euler_ratio, rk4_ratio;
    Rows rows;
    std::string crossing;
    double previous_x = std::nan(""), previous_ratio = std::nan("");
    for (const auto& [omega_Ts, by_method] : by_stiffness) {
      const auto mean_of = [&](const char* m) {
        return by_method.count(m) ? mean(by_method.at(m)) : std::nan("");
      };
      x.push_back(omega_Ts);
      euler.push_back(mean_of("euler"));
      heun.push_back(mean_of("heun"));
      rk4.push_back(mean_of("rk4"));
      euler_ratio.push_back(euler.back() / heun.back());
      rk4_ratio.push_back(rk4.back() / heun.back());
      if (std::isfinite(previous_ratio) &&
          (previous_ratio - paper_euler) * (euler_ratio.back() - paper_euler) <= 0.0) {
        crossing += (crossing.empty() ? "" : "; ") + std::string("between ") + fmt(previous_x) +
                    " and " + fmt(omega_Ts);
      }
      previous_x = omega_Ts;
      previous_ratio = euler_ratio.back();
      std::vector<std::string> row{fmt(omega_Ts), fmt(omega_Ts / sampling_time.at(key))};
      for (const char* m : {"euler", "heun", "rk4"}) {
        row.push_back(by_method.count(m) ? mean_and_interval(by_method.at(m)) : "n/a");
      }
      row.push_back(fmt(euler_ratio.back(), 3));
      row.push_back(fmt(rk4_ratio.back(), 3));
      rows.push_back(row);
    }
    const std::string name = "st" + std::to_string(figure);
    std::string script = "set termoption noenhanced\nset grid\nset key below\n" +
                         data_block_text({name, {x, euler, heun, rk4, euler_ratio, rk4_ratio}}) +
                         "set multiplot layout 1,2 title " + gnuplot_quote(key[1] + ", " + key[0]) +
                         "\nset xlabel 'omega_n Ts (-)'\nset logscale y\n"
                         "set ylabel 'RMS error, whole run (rad/s)'\nplot ";
    const char* names[] = {"Euler", "Euler-Heun", "RK4"};
    std::vector<std::string> errors, ratios;
    for (int m = 0; m < 3; ++m) {
      errors.push_back("$" + name + " using 1:" + std::to_string(2 + m) +
                       " with linespoints lw 1.5 pt " + std::to_string(5 + 2 * m) +
                       series_style(static_cast<std::size_t>(m)) + title(names[m]));
    }
    ratios.push_back("$" + name + " using 1:5 with linespoints lw 1.5 pt 5" + series_style(0) +
                     title("Euler / Euler-Heun"));
    ratios.push_back("$" + name + " using 1:6 with linespoints lw 1.5 pt 9" + series_style(2) +
                     title("RK4 / Euler-Heun"));
    ratios.push_back(fmt(paper_euler, 4) + " with lines dt 2 lw 1.5" + series_colour(0) +
                     title("paper: Euler / Euler-Heun"));
    ratios.push_back(fmt(paper_rk4, 4) + " with lines dt 2 lw 1.5" + series_colour(2) +
                     title("paper: RK4 / Euler-Heun"));
    script += plot_list(errors) + "\nset ylabel 'ratio to Euler-Heun (-)'\nplot " +
              plot_list(ratios) + "\nunset multiplot\n";
    add_figure(c, "stiffness_" + std::to_string(figure++), script, 1100, 520,
               key[1] + ": Table I's errors and ratios against omega_n Ts.");
    c.doc.paragraph(
        (crossing.empty() ? "The Euler / Euler-Heun ratio does not reach the paper's " +
                                fmt(paper_euler, 3) + " in this range."
                          : "The Euler / Euler-Heun ratio crosses the paper's " +
                                fmt(paper_euler, 3) + " at omega_n Ts " + crossing + ".") +
        (not_ok[key]
             ? " " + std::to_string(not_ok[key]) + " of the runs did not end ok (see Failures)."
             : ""));
    c.doc.table({"omega_n Ts (-)", "omega_n (rad/s)", "Euler (rad/s)", "Euler-Heun (rad/s)",
                 "RK4 (rad/s)", "Euler / Heun", "RK4 / Heun"},
                rows);
  }
}

void table_one(Context& c) {
  c.doc.section("table-i", "Table I: discretisation of the prediction model");
  // An experiment enters the table when its velocity runs use more than one
  // discretisation (by a sweep, or by controllers that fix their own) on one
  // plant (a stiffness study, over several, has its own section).
  std::map<std::string, std::set<std::string>> methods_of;
  std::map<std::string, std::set<double>> frequencies_of;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.objective == "velocity" && !run.discretisation.empty()) {
      methods_of[run.experiment].insert(run.discretisation);
      frequencies_of[run.experiment].insert(
          resolved_number(run, schema::resolved::kModelNaturalFrequency));
    }
  }
  // (experiment, scenario, controller [other sweep fields]) -> discretisation -> RMS errors
  std::map<std::vector<std::string>, std::map<std::string, std::vector<double>>> whole, settled;
  std::map<std::vector<std::string>, std::set<std::string>> estimators;
  for (const ClosedLoopRecord& run : c.results.runs) {
    if (run.objective != "velocity" || methods_of[run.experiment].size() < 2 ||
        frequencies_of[run.experiment].size() > 1) {
      continue;
    }
    const std::string rest = without_field(run.variant, "discretisation");
    const std::vector<std::string> key{
        run.experiment, run.scenario,
        rest.empty() ? run.controller : run.controller + " [" + rest + "]"};
    whole[key][run.discretisation].push_back(summary_number(run, schema::summary::kRmsError));
    settled[key][run.discretisation].push_back(
        summary_number(run, schema::summary::kRmsErrorSettled));
    estimators[key].insert(json_text(
        at(at(run.record, schema::key::kResolved), schema::resolved::kEstimatorDiscretisation)));
  }
  if (whole.empty()) {
    c.doc.paragraph(
        "This campaign has no experiment that runs a velocity scenario with more than one "
        "discretisation of the prediction model on one rig.");
    stiffness(c);
    return;
  }
  c.doc.paragraph(
      "RMS velocity tracking error (rad/s) over the whole run and after settling, with the "
      "controller's prediction model discretised by Euler, Euler-Heun and RK4, beside the "
      "paper's Table I: the mean over seeds +- the half-width of its 95 % Student t interval "
      "(a mean alone for one seed), and the ratios of the whole-run means to Euler-Heun's. The "
      "estimator column names the UKF's model: fixed, the table compares prediction models "
      "alone; 'follows' means it changes with the controller's. The paper's values come from "
      "its own parameters and reference, so compare the ordering and the ratios, not the "
      "figures.");
  Rows rows{{"paper (Dang and Aschemann, Table I)", "", "", "", "1",
             fmt(kPaperTableOne.at("euler"), 4), fmt(kPaperTableOne.at("heun"), 4),
             fmt(kPaperTableOne.at("rk4"), 4),
             fmt(kPaperTableOne.at("euler") / kPaperTableOne.at("heun"), 3),
             fmt(kPaperTableOne.at("rk4") / kPaperTableOne.at("heun"), 3), "", "", ""}};
  for (const auto& [key, by_method] : whole) {
    std::size_t seeds = 0;
    for (const auto& [method, values] : by_method) seeds = std::max(seeds, values.size());
    const std::set<std::string>& estimator = estimators[key];
    std::vector<std::string> row{key[2], key[1], key[0],
                                 estimator.size() == 1 ? *estimator.begin() : "follows",
                                 std::to_string(seeds)};
    for (const char* m : {"euler", "heun", "rk4"}) {
      row.push_back(by_method.count(m) ? mean_and_interval(by_method.at(m)) : "n/a");
    }
    row.push_back(ratio_text(by_method, "euler"));
    row.push_back(ratio_text(by_method, "rk4"));
    for (const char* m : {"euler", "heun", "rk4"}) {
      row.push_back(settled[key].count(m) ? mean_and_interval(settled[key].at(m)) : "n/a");
    }
    rows.push_back(row);
  }
  c.doc.table({"controller", "scenario", "experiment", "estimator", "seeds", "Euler (rad/s)",
               "Euler-Heun (rad/s)", "RK4 (rad/s)", "Euler / Heun", "RK4 / Heun",
               "Euler settled (rad/s)", "Euler-Heun settled (rad/s)", "RK4 settled (rad/s)"},
              rows);
  stiffness(c);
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
  namespace r = schema::resolved;
  // What each configuration solved, as the runs resolved it (plant draws left out).
  Rows controllers, scenarios, parameters;
  std::set<std::string> seen_controllers, seen_scenarios, seen_sets;
  for (const ClosedLoopRecord& run : c.results.runs) {
    const Json& resolved = at(run.record, schema::key::kResolved);
    if (resolved.is_null() || !run.draw().empty()) continue;
    const Json& cost = at(resolved, r::kCost);
    if (seen_controllers.insert(run.configuration() + " " + run.objective).second) {
      const Json& solver = at(resolved, r::kSolver);
      controllers.push_back(
          {run.configuration() + " (" + run.objective + ")", json_text(at(resolved, r::kHorizon)),
           fmt_time(number(at(resolved, r::kSamplingTime))),
           json_text(at(resolved, r::kDiscretisation)),
           json_text(at(resolved, r::kEstimatorDiscretisation)),
           cost.is_object()
               ? "w1 " + json_text(at(cost, "w1")) + ", w2 " + json_text(at(cost, "w2")) + ", w3 " +
                     json_text(at(cost, "w3")) + ", w4 " + json_text(at(cost, "w4")) + ", p " +
                     json_text(at(cost, "p")) + " (pressure " +
                     json_text(at(cost, "pressure_term")) + " in " +
                     json_text(at(cost, "pressure_unit")) + ")"
               : "n/a",
           json_text(at(solver, "name")) + " " + json_text(at(solver, "options")),
           fmt_time(number(at(resolved, r::kDeadline))),
           json_text(at(resolved, r::kModelParameters))});
    }
    const Json& scenario = at(at(run.record, schema::key::kDefinition), "scenario");
    if (seen_scenarios.insert(run.scenario + " " + json_text(at(resolved, r::kPlantParameters)))
            .second) {
      scenarios.push_back(
          {run.scenario, json_text(at(scenario, "duration_s")) + " s",
           json_text(at(scenario, "reference")),
           json_text(at(scenario, "pump_speed_rpm")) + json_text(at(scenario, "pump_speed")),
           json_text(at(scenario, "load_torque")), json_text(at(scenario, "sensor")),
           json_text(at(resolved, r::kPlantParameters))});
    }
    for (const auto& [which, name_key, values_key] :
         {std::tuple{"plant", r::kPlantParameters, r::kPlantParameterValues},
          std::tuple{"model", r::kModelParameters, r::kModelParameterValues}}) {
      const Json& values = at(resolved, values_key);
      const std::string name = json_text(at(resolved, name_key));
      if (!values.is_object() || !seen_sets.insert(name + " " + values.dump()).second) continue;
      std::string text;
      for (const auto& [key, value] : values.items()) {
        text += (text.empty() ? "" : ", ") + key + " " + fmt(number(value), 4);
      }
      parameters.push_back({name, text});
    }
  }
  if (!controllers.empty()) {
    c.doc.subsection("Controllers as they ran");
    c.doc.table({"configuration", "N", "Ts", "prediction model", "estimator model", "cost weights",
                 "solver and options", "deadline", "model parameters"},
                controllers);
    c.doc.subsection("Scenarios");
    c.doc.table({"scenario", "duration", "reference", "pump speed", "load torque", "sensor noise",
                 "plant parameters"},
                scenarios);
    c.doc.subsection("Parameter values");
    c.doc.table({"set", "values (SI units, docs/parameters.md)"}, parameters);
  }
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
  for (const auto& [id, name] : std::vector<std::pair<std::string, std::string>>{
           {"recommendation", "Accuracy and recommendation"},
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
