#include "reports/table_one_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {
namespace {

// The paper's Table I: RMS velocity error (rad/s) by discretisation.
const std::map<std::string, double> kPaperTableOne = {
    {"euler", 0.4279}, {"heun", 0.2571}, {"rk4", 0.2219}};
const double kPaperEulerRatio = kPaperTableOne.at("euler") / kPaperTableOne.at("heun");
const double kPaperRk4Ratio = kPaperTableOne.at("rk4") / kPaperTableOne.at("heun");

using ByMethod = std::map<std::string, std::vector<double>>;

// Mean and the half-width of its 95 % Student t interval ("n/a" for one value).
std::string mean_and_interval(const std::vector<double>& values) {
  const stats::Interval i = stats::mean_interval(values);
  if (i.n == 0) return "n/a";
  if (i.n < 2) return fmt(i.mean, 4);
  const double half = i.high - i.mean;
  // Equal runs (no sensor noise: the seed changes nothing) differ by rounding only.
  return fmt(i.mean, 4) + " +- " + (half <= 1e-12 * std::abs(i.mean) ? "0" : fmt(half, 2));
}

std::string ratio_text(const ByMethod& by_method, const char* method) {
  if (!by_method.count(method) || !by_method.count("heun")) return "n/a";
  return fmt(mean(by_method.at(method)) / mean(by_method.at("heun")), 3);
}

// A cell per method: its mean and interval, or n/a.
void add_means(std::vector<std::string>& row, const ByMethod& by_method) {
  for (const char* m : {"euler", "heun", "rk4"}) {
    row.push_back(by_method.count(m) ? mean_and_interval(by_method.at(m)) : "n/a");
  }
}

std::string study_title(const std::vector<std::string>& key) {
  return key[1] + ", " + key[0] + (key.size() == 3 ? ", " + key[2] : "");
}

// An experiment enters Table I when its velocity runs use more than one
// discretisation (by a sweep, or by controllers that fix their own) on one
// plant (a stiffness study, over several, has its own part). Its rows:
// the paper's, then one per controller [other sweep fields].
Rows table_rows(const ResultsFolder& results) {
  std::map<std::string, std::set<std::string>> methods_of;
  std::map<std::string, std::set<double>> frequencies_of;
  for (const ClosedLoopRecord& run : results.runs) {
    if (run.objective == "velocity" && !run.discretisation.empty()) {
      methods_of[run.experiment].insert(run.discretisation);
      frequencies_of[run.experiment].insert(
          resolved_number(run, schema::resolved::kModelNaturalFrequency));
    }
  }
  // (experiment, scenario, controller [other sweep fields]) -> discretisation -> RMS errors
  std::map<std::vector<std::string>, ByMethod> whole, settled;
  std::map<std::vector<std::string>, std::set<std::string>> estimators;
  for (const ClosedLoopRecord& run : results.runs) {
    if (run.objective != "velocity" || methods_of[run.experiment].size() < 2 ||
        frequencies_of[run.experiment].size() > 1) {
      continue;
    }
    const std::string rest = without_field(run.variant, "discretisation");
    const std::vector<std::string> key{
        run.experiment, run.scenario,
        rest.empty() ? run.controller : run.controller + " [" + rest + "]"};
    whole[key][run.discretisation].push_back(run.summary.rms_error);
    settled[key][run.discretisation].push_back(run.summary.rms_error_settled);
    estimators[key].insert(json_text(
        at(at(run.record, schema::key::kResolved), schema::resolved::kEstimatorDiscretisation)));
  }
  if (whole.empty()) return {};
  Rows rows{{"paper (Dang and Aschemann, Table I)", "", "", "", "1",
             fmt(kPaperTableOne.at("euler"), 4), fmt(kPaperTableOne.at("heun"), 4),
             fmt(kPaperTableOne.at("rk4"), 4), fmt(kPaperEulerRatio, 3), fmt(kPaperRk4Ratio, 3), "",
             "", ""}};
  for (const auto& [key, by_method] : whole) {
    std::size_t seeds = 0;
    for (const auto& [method, values] : by_method) seeds = std::max(seeds, values.size());
    const std::set<std::string>& estimator = estimators[key];
    std::vector<std::string> row{key[2], key[1], key[0],
                                 estimator.size() == 1 ? *estimator.begin() : "follows",
                                 std::to_string(seeds)};
    add_means(row, by_method);
    row.push_back(ratio_text(by_method, "euler"));
    row.push_back(ratio_text(by_method, "rk4"));
    add_means(row, settled[key]);
    rows.push_back(row);
  }
  return rows;
}

// The runs of each study: (scenario, controller [rest], zeta) -> omega_n Ts
// -> discretisation -> RMS errors, over experiments (a stiffness sweep takes
// its nominal rig from Table I's runs).
struct StudyRuns {
  std::map<std::vector<std::string>, std::map<double, ByMethod>> studies;
  std::map<std::vector<std::string>, int> not_ok;
  std::map<std::vector<std::string>, double> sampling_time, damping;
};

StudyRuns study_runs(const ResultsFolder& results) {
  StudyRuns s;
  for (const ClosedLoopRecord& run : results.runs) {
    if (run.objective != "velocity" || run.discretisation.empty() || !run.draw().empty()) continue;
    const double omega_n = resolved_number(run, schema::resolved::kModelNaturalFrequency);
    const double Ts = resolved_number(run, schema::resolved::kSamplingTime);
    if (!std::isfinite(omega_n * Ts)) continue;
    const std::string rest =
        without_field(without_field(run.variant, "discretisation"), "parameter_set");
    std::vector<std::string> key{
        run.scenario, rest.empty() ? run.controller : run.controller + " [" + rest + "]"};
    // One curve per damping ratio (older results folders do not record it).
    const double zeta = resolved_number(run, schema::resolved::kModelDampingRatio);
    if (std::isfinite(zeta)) {
      key.push_back("zeta " + fmt(zeta, 2));
      s.damping[key] = std::stod(fmt(zeta, 2));  // the curve's zeta, as its label rounds it
    }
    s.studies[key][std::stod(fmt(omega_n * Ts, 3))][run.discretisation].push_back(
        run.summary.rms_error);
    s.not_ok[key] += run.status != schema::status::kOk;
    s.sampling_time[key] = Ts;
  }
  // A study needs two rigs and two methods.
  std::erase_if(s.studies, [](const auto& study) {
    std::set<std::string> methods;
    for (const auto& [x, by_method] : study.second) {
      for (const auto& [m, values] : by_method) methods.insert(m);
    }
    return study.second.size() < 2 || methods.size() < 2;
  });
  return s;
}

StiffnessStudy stiffness_study(const std::vector<std::string>& key,
                               const std::map<double, ByMethod>& by_stiffness,
                               double sampling_time) {
  StiffnessStudy study;
  study.title = study_title(key);
  std::vector<std::string> crossings;
  for (const auto& [omega_Ts, by_method] : by_stiffness) {
    const ByMethod& methods = by_method;  // a lambda may not capture a structured binding
    const auto mean_of = [&methods](const char* m) {
      return methods.count(m) ? mean(methods.at(m)) : std::nan("");
    };
    if (!study.euler_ratio.empty() && std::isfinite(study.euler_ratio.back())) {
      const double previous = study.euler_ratio.back();
      const double ratio = mean_of("euler") / mean_of("heun");
      if ((previous - kPaperEulerRatio) * (ratio - kPaperEulerRatio) <= 0.0) {
        crossings.push_back("between " + fmt(study.omega_Ts.back()) + " and " + fmt(omega_Ts));
      }
    }
    study.omega_Ts.push_back(omega_Ts);
    study.euler.push_back(mean_of("euler"));
    study.heun.push_back(mean_of("heun"));
    study.rk4.push_back(mean_of("rk4"));
    study.euler_ratio.push_back(study.euler.back() / study.heun.back());
    study.rk4_ratio.push_back(study.rk4.back() / study.heun.back());
    std::vector<std::string> row{fmt(omega_Ts), fmt(omega_Ts / sampling_time)};
    add_means(row, by_method);
    row.push_back(fmt(study.euler_ratio.back(), 3));
    row.push_back(fmt(study.rk4_ratio.back(), 3));
    study.rows.push_back(row);
  }
  study.crossing = join(crossings, "; ");
  return study;
}

// The map of a controller on a scenario over its damping ratios, where it
// has two or more frequencies and dampings, with the cell closest to the
// paper's pair of ratios (relative distance, both ratios alike).
std::optional<DampingMap> damping_map(const std::string& title, const std::vector<MapCell>& cells,
                                      int index) {
  std::set<double> frequencies, dampings;
  for (const MapCell& m : cells) frequencies.insert(m.omega_Ts), dampings.insert(m.zeta);
  if (frequencies.size() < 2 || dampings.size() < 2) return std::nullopt;
  const auto distance = [&](const MapCell& m) {
    return std::hypot(m.euler_ratio / kPaperEulerRatio - 1.0, m.rk4_ratio / kPaperRk4Ratio - 1.0);
  };
  DampingMap map{title, index, {}, {}, std::nullopt};
  for (const MapCell& m : cells) {
    if (!std::isfinite(distance(m))) continue;
    // A cell where Euler-Heun itself loses the reference says nothing of Table I.
    const bool tracks = m.heun_rms <= 2.0 * kPaperTableOne.at("heun");
    if (tracks && (!map.closest || distance(m) < distance(*map.closest))) map.closest = m;
    map.cells.push_back(m);
    map.rows.push_back({fmt(m.omega_Ts), fmt(m.zeta), fmt(m.euler_ratio, 3), fmt(m.rk4_ratio, 3),
                        fmt(m.heun_rms, 3)});
  }
  if (map.cells.empty()) return std::nullopt;
  return map;
}

}  // namespace

TableOneView collect_table_one(const ResultsFolder& results) {
  TableOneView view;
  view.table = table_rows(results);
  const StudyRuns runs = study_runs(results);
  std::map<std::pair<std::string, std::string>, std::vector<MapCell>> cells;
  for (const auto& [key, by_stiffness] : runs.studies) {
    StiffnessStudy study = stiffness_study(key, by_stiffness, runs.sampling_time.at(key));
    study.not_ok = runs.not_ok.at(key);
    if (runs.damping.count(key)) {
      for (std::size_t i = 0; i < study.omega_Ts.size(); ++i) {
        cells[{key[0], key[1]}].push_back({study.omega_Ts[i], runs.damping.at(key),
                                           study.euler_ratio[i], study.rk4_ratio[i],
                                           study.heun[i]});
      }
    }
    view.stiffness.push_back(std::move(study));
  }
  int index = 0;
  for (const auto& [key, of_map] : cells) {
    if (auto map = damping_map(key.second + ", " + key.first, of_map, index++)) {
      view.maps.push_back(std::move(*map));
    }
  }
  return view;
}

void plot_stiffness(Context& c, const StiffnessStudy& study, int index) {
  const std::string name = "st" + std::to_string(index);
  PlotScript script({"grid", "key below"});
  script
      .data({name,
             {study.omega_Ts, study.euler, study.heun, study.rk4, study.euler_ratio,
              study.rk4_ratio}})
      .set("multiplot layout 1,2 title " + gnuplot_quote(study.title))
      .set("xlabel 'omega_n Ts (-)'")
      .set("logscale y")
      .set("ylabel 'RMS error, whole run (rad/s)'");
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
  ratios.push_back(fmt(kPaperEulerRatio, 4) + " with lines dt 2 lw 1.5" + series_colour(0) +
                   title("paper: Euler / Euler-Heun"));
  ratios.push_back(fmt(kPaperRk4Ratio, 4) + " with lines dt 2 lw 1.5" + series_colour(2) +
                   title("paper: RK4 / Euler-Heun"));
  script.plot(errors).set("ylabel 'ratio to Euler-Heun (-)'").plot(ratios).line("unset multiplot");
  add_figure(c, "stiffness_" + std::to_string(index), script.text(), 1100, 520,
             study.title + ": Table I's errors and ratios against omega_n Ts.");
}

void plot_damping_map(Context& c, const DampingMap& map) {
  const std::string name = "dm" + std::to_string(map.index);
  std::vector<double> x, y, euler, rk4;
  for (const MapCell& m : map.cells) {
    x.push_back(m.omega_Ts), y.push_back(m.zeta), euler.push_back(m.euler_ratio);
    rk4.push_back(m.rk4_ratio);
  }
  PlotScript script({"grid"});
  script.line("unset key")
      .set("logscale y")
      .set("logscale cb")
      .set("xlabel 'omega_n Ts (-)'")
      .set("ylabel 'damping ratio zeta (-)'")
      .set("cblabel 'Euler / Euler-Heun'")
      .set("offsets 0.05, 0.05, 0, 0")
      .set("title " + gnuplot_quote(map.title +
                                    ": Euler / Euler-Heun (colour) and RK4 / Euler-Heun; the "
                                    "paper: " +
                                    fmt(kPaperEulerRatio, 3) + " and " + fmt(kPaperRk4Ratio, 3)))
      .data({name, {x, y, euler, rk4}})
      .line("plot $" + name + " using 1:2:3 with points pt 5 ps 4 palette, $" + name +
            " using 1:2:(sprintf('%.2f / %.2f', $3, $4)) with labels offset 0,1.6 font ',9'");
  add_figure(c, "damping_map_" + std::to_string(map.index), script.text(), 900, 560,
             map.title + ": Table I's ratios over omega_n Ts and zeta.");
}

namespace {

void write_stiffness(Context& c, const std::vector<StiffnessStudy>& studies) {
  c.doc.subsection("Stiffness: the ratios against omega_n Ts");
  c.doc.paragraph(
      "The same study on rigs of different hydraulic stiffness: C_H and J_V of plant and model "
      "scaled together move the natural frequency omega_n of the pressure/speed mode "
      "(core/parameters.hpp). One explicit Euler step amplifies a lightly damped mode once "
      "omega_n Ts is large enough, Euler-Heun and RK4 much later, so the ratios of Table I depend "
      "on the rig. Whole-run RMS error (rad/s), mean +- 95 % interval over seeds; the dashed "
      "lines are the paper's ratios (Euler / Heun " +
      fmt(kPaperEulerRatio, 3) + ", RK4 / Heun " + fmt(kPaperRk4Ratio, 3) + ").");
  for (std::size_t index = 0; index < studies.size(); ++index) {
    const StiffnessStudy& study = studies[index];
    plot_stiffness(c, study, static_cast<int>(index));
    std::string text = study.crossing.empty()
                           ? "The Euler / Euler-Heun ratio does not reach the paper's " +
                                 fmt(kPaperEulerRatio, 3) + " in this range."
                           : "The Euler / Euler-Heun ratio crosses the paper's " +
                                 fmt(kPaperEulerRatio, 3) + " at omega_n Ts " + study.crossing +
                                 ".";
    if (study.not_ok) {  // appended piece by piece: gcc 12's -Wrestrict
      text += " ";
      text += std::to_string(study.not_ok) + " of the runs did not end ok (see Failures).";
    }
    c.doc.paragraph(text);
    c.doc.table({"omega_n Ts (-)", "omega_n (rad/s)", "Euler (rad/s)", "Euler-Heun (rad/s)",
                 "RK4 (rad/s)", "Euler / Heun", "RK4 / Heun"},
                study.rows);
  }
}

void write_damping_map(Context& c, const DampingMap& map) {
  plot_damping_map(c, map);
  const std::string paper_heun = fmt(kPaperTableOne.at("heun"), 4);
  if (!map.closest) {
    c.doc.paragraph("In no cell does Euler-Heun track within twice the paper's " + paper_heun +
                    " rad/s.");
  } else {
    const MapCell& m = *map.closest;
    const bool within = m.heun_rms >= 0.5 * kPaperTableOne.at("heun");
    c.doc.paragraph("Of the cells where Euler-Heun tracks within twice the paper's " + paper_heun +
                    " rad/s, the closest to the paper's ratios (" + fmt(kPaperEulerRatio, 3) +
                    " and " + fmt(kPaperRk4Ratio, 3) + ") is omega_n Ts " + fmt(m.omega_Ts) +
                    ", zeta " + fmt(m.zeta) + ": Euler / Heun " + fmt(m.euler_ratio, 3) +
                    ", RK4 / Heun " + fmt(m.rk4_ratio, 3) + ", Euler-Heun RMS " +
                    fmt(m.heun_rms, 3) + " rad/s" + (within ? "." : ", below half the paper's."));
  }
  c.doc.table({"omega_n Ts (-)", "zeta (-)", "Euler / Heun", "RK4 / Heun", "Euler-Heun (rad/s)"},
              map.rows);
}

}  // namespace

void write_table_one(Context& c, const TableOneView& view) {
  if (view.table.empty()) {
    c.doc.paragraph(
        "This campaign has no experiment that runs a velocity scenario with more than one "
        "discretisation of the prediction model on one rig.");
  } else {
    c.doc.paragraph(
        "RMS velocity tracking error (rad/s) over the whole run and after settling, with the "
        "controller's prediction model discretised by Euler, Euler-Heun and RK4, beside the "
        "paper's Table I: the mean over seeds +- the half-width of its 95 % Student t interval "
        "(a mean alone for one seed), and the ratios of the whole-run means to Euler-Heun's. The "
        "estimator column names the UKF's model: fixed, the table compares prediction models "
        "alone; 'follows' means it changes with the controller's. The paper's values come from "
        "its own parameters and reference, so compare the ordering and the ratios, not the "
        "figures.");
    c.doc.table({"controller", "scenario", "experiment", "estimator", "seeds", "Euler (rad/s)",
                 "Euler-Heun (rad/s)", "RK4 (rad/s)", "Euler / Heun", "RK4 / Heun",
                 "Euler settled (rad/s)", "Euler-Heun settled (rad/s)", "RK4 settled (rad/s)"},
                view.table);
  }
  if (!view.stiffness.empty()) write_stiffness(c, view.stiffness);
  for (const DampingMap& map : view.maps) write_damping_map(c, map);
}

}  // namespace hst::report::detail
