#include "reports/robustness_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

// "C_H 0.71, J_V 1.12": the plant/model ratio of each parameter that differs.
std::string parameter_ratios(const ClosedLoopRecord& run) {
  const Json& resolved = at(run.record, schema::key::kResolved);
  const Json& plant = at(resolved, schema::resolved::kPlantParameterValues);
  const Json& model = at(resolved, schema::resolved::kModelParameterValues);
  if (!plant.is_object()) return "n/a";
  std::vector<std::string> ratios;
  for (const auto& [key, value] : plant.items()) {
    const double ratio = number(value) / number(at(model, key.c_str()));
    if (std::isfinite(ratio) && std::abs(ratio - 1.0) > 1e-9) {
      ratios.push_back(key + " " + fmt(ratio, 3));
    }
  }
  return ratios.empty() ? "nominal" : join(ratios, ", ");
}

std::string with_interval(double value, double low, double high) {
  if (!std::isfinite(value)) return "n/a";
  return fmt(value) + " [" + fmt(low) + ", " + fmt(high) + "]";
}

std::string percent_with_interval(double value, double low, double high) {
  return percent(value) + " [" + percent(low) + ", " + percent(high) + "]";
}

template <typename Row>
bool is_of(const Row& row, const RobustnessGroup& g) {
  return row.experiment == g.experiment && row.scenario == g.scenario;
}

// A configuration's row, its box and its worst run.
void add_configuration(const record::RobustnessRow& row,
                       const std::vector<const ClosedLoopRecord*>& runs, RobustnessGroup& g) {
  const std::string number_in_table = std::to_string(g.table.size() + 1);
  g.table.push_back(
      {number_in_table, row.configuration, std::to_string(row.runs), std::to_string(row.draws),
       std::to_string(row.seeds),
       with_interval(row.rms_settled_mean, row.rms_settled_mean_ci_low,
                     row.rms_settled_mean_ci_high),
       with_interval(row.rms_settled_median, row.rms_settled_median_ci_low,
                     row.rms_settled_median_ci_high),
       with_interval(row.rms_settled_p95, row.rms_settled_p95_ci_low, row.rms_settled_p95_ci_high),
       fmt(row.rms_settled_worst),
       percent_with_interval(row.failure_rate, row.failure_rate_ci_low, row.failure_rate_ci_high),
       percent_with_interval(row.deadline_miss_rate, row.deadline_miss_rate_ci_low,
                             row.deadline_miss_rate_ci_high)});
  std::vector<double> values;
  const ClosedLoopRecord* worst = nullptr;
  for (const ClosedLoopRecord* run : runs) {
    const double rms = run->summary.rms_error_settled;
    if (!std::isfinite(rms)) continue;
    values.push_back(rms);
    if (!worst || rms > worst->summary.rms_error_settled) worst = run;
  }
  if (worst) {
    g.worst.push_back({row.configuration, worst->draw().empty() ? "-" : worst->draw(),
                       std::to_string(worst->seed), fmt(worst->summary.rms_error_settled),
                       worst->status, json_text(at(worst->record, schema::key::kId)),
                       parameter_ratios(*worst)});
  }
  if (values.empty()) return;
  g.boxes.push_back(std::move(values));
  g.box_numbers.push_back(number_in_table);
}

void add_pairs(const record::Robustness& robustness, RobustnessGroup& g) {
  for (const record::RobustnessPair& row : robustness.pairs) {
    if (!is_of(row, g)) continue;
    g.pairs.push_back({row.configuration_a, row.configuration_b, std::to_string(row.pairs),
                       percent(row.a_better_fraction, 3),
                       with_interval(row.mean_difference, row.mean_difference_ci_low,
                                     row.mean_difference_ci_high),
                       row.distinguishable ? "yes" : "no"});
  }
}

void add_sensitivity(const record::Robustness& robustness, RobustnessGroup& g) {
  std::map<std::string, std::vector<std::pair<double, std::string>>> ranking;
  for (const record::RobustnessSensitivity& row : robustness.sensitivity) {
    if (is_of(row, g)) ranking[row.configuration].emplace_back(row.spearman_rho, row.parameter);
  }
  for (auto& [configuration, rhos] : ranking) {
    std::sort(rhos.begin(), rhos.end(),
              [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
    std::vector<std::string> parts;
    for (const auto& [rho, parameter] : rhos) parts.push_back(parameter + " " + fmt(rho, 2));
    g.sensitivity.push_back({configuration, join(parts, ", ")});
  }
}

}  // namespace

std::vector<RobustnessGroup> collect_robustness(const ResultsFolder& results) {
  std::map<std::pair<std::string, std::string>, std::vector<const record::RobustnessRow*>> rows_of;
  for (const record::RobustnessRow& row : results.robustness.summary) {
    rows_of[{row.experiment, row.scenario}].push_back(&row);
  }
  std::vector<RobustnessGroup> groups;
  for (const auto& [where, rows] : rows_of) {
    RobustnessGroup g;
    g.experiment = where.first;
    g.scenario = where.second;
    g.unit = unit_of(results, g.scenario);
    std::map<std::string, std::vector<const ClosedLoopRecord*>> runs_of;
    for (const ClosedLoopRecord& run : results.runs) {
      if (run.experiment == g.experiment && run.scenario == g.scenario) {
        runs_of[run.configuration()].push_back(&run);
      }
    }
    g.torque = !runs_of.empty() && !runs_of.begin()->second.empty() &&
               runs_of.begin()->second.front()->objective == "torque";
    for (const record::RobustnessRow* row : rows) {
      add_configuration(*row, runs_of[row->configuration], g);
    }
    add_pairs(results.robustness, g);
    add_sensitivity(results.robustness, g);
    groups.push_back(std::move(g));
  }
  return groups;
}

void plot_robustness(Context& c, const RobustnessGroup& g, int index) {
  if (g.boxes.empty()) return;
  PlotScript script({"grid ytics", "style fill solid 0.25 border -1",
                     "style boxplot outliers pointtype 7", "style data boxplot", "boxwidth 0.5",
                     "xtics nomirror"});
  script.set(std::string("ylabel 'RMS error after settling (") + (g.torque ? "N m" : "rad/s") +
             ")'");
  std::vector<std::string> xtics, plots;
  for (std::size_t b = 0; b < g.boxes.size(); ++b) {
    const std::string x = std::to_string(b + 1);
    const std::string name = "box" + std::to_string(index) + "_" + x;
    script.data({name, {g.boxes[b]}});
    xtics.push_back("'" + g.box_numbers[b] + "' " + x);
    plots.push_back("$" + name + " using (" + x + "):1 notitle");
  }
  script.set("xrange [0.5:" + std::to_string(g.boxes.size()) + ".5]")
      .set("xtics (" + join(xtics, ", ") + ")")
      .line("plot " + join(plots, ", "));
  add_figure(c, "robustness_" + std::to_string(index), script.text(), 1000, 480,
             g.experiment + " / " + g.scenario +
                 ": RMS tracking error after settling across plant draws and seeds, one box "
                 "per configuration, numbered as in the table below (median, quartiles, "
                 "whiskers at 1.5 IQR, outliers as points).");
}

void write_robustness(Context& c, const std::vector<RobustnessGroup>& groups) {
  if (groups.empty()) {
    c.doc.paragraph(
        "No experiment in this campaign repeats a configuration over plant draws (draws: K) or "
        "seeds, so there is no spread to show.");
    return;
  }
  c.doc.paragraph(
      "Per experiment and scenario, each configuration over its runs (plant draws x seeds): the "
      "RMS tracking error after settling (rad/s for velocity, N m for torque) with seeded "
      "bootstrap 95 % intervals, the rate of runs that did not end ok (a lost reference "
      "included) and of runs with a deadline miss with exact Clopper-Pearson 95 % intervals; the "
      "paired comparison of two configurations on the same plants and seeds (a Student t "
      "interval); the worst run of "
      "each; and the rank correlation (Spearman) "
      "of the error with each drawn parameter's plant/model ratio (docs/results.md).");
  int index = 0;
  for (const RobustnessGroup& g : groups) {
    c.doc.subsection(g.experiment + " / " + g.scenario);
    plot_robustness(c, g, index++);
    const std::string unit = " (" + g.unit + ")";
    c.doc.table({"#", "configuration", "runs", "draws", "seeds", "mean" + unit + " [95 % CI]",
                 "median" + unit + " [95 % CI]", "p95" + unit + " [95 % CI]", "worst" + unit,
                 "not ok [95 % CI]", "deadline misses [95 % CI]"},
                g.table);
    if (!g.pairs.empty()) {
      c.doc.begin_details("Paired comparisons (" + std::to_string(g.pairs.size()) + " pairs)");
      c.doc.table({"a", "b", "pairs (same draw and seed)", "a better",
                   "mean of a - b" + unit + " [95 % CI]", "told apart at 95 %"},
                  g.pairs);
      c.doc.end_details();
    }
    c.doc.begin_details("The worst run of each configuration");
    c.doc.table({"configuration", "worst draw", "seed", "RMS settled" + unit, "status", "run",
                 "plant / model parameters"},
                g.worst);
    c.doc.end_details();
    if (!g.sensitivity.empty()) {
      c.doc.table({"configuration", "Spearman rho of the error with plant/model, strongest first"},
                  g.sensitivity);
    }
  }
}

}  // namespace hst::report::detail
