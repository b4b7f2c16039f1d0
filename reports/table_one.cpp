// The report's Table I section (the prediction model's discretisation,
// with intervals over seeds and the ratios to Euler-Heun) and the stiffness
// study (the same ratios against omega_n Ts).
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>

#include "reports/gnuplot.hpp"
#include "reports/report_page.hpp"
#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst::report::detail {
namespace {

// The paper's Table I: RMS velocity error (rad/s) by discretisation.
const std::map<std::string, double> kPaperTableOne = {
    {"euler", 0.4279}, {"heun", 0.2571}, {"rk4", 0.2219}};

// ---- 6. Table I --------------------------------------------------------------

// Mean and the half-width of its 95 % Student t interval ("n/a" for one value).
std::string mean_and_interval(const std::vector<double>& values) {
  const stats::Interval i = stats::mean_interval(values);
  if (i.n == 0) return "n/a";
  if (i.n < 2) return fmt(i.mean, 4);
  const double half = i.high - i.mean;
  // Equal runs (no sensor noise: the seed changes nothing) differ by rounding only.
  return fmt(i.mean, 4) + " +- " + (half <= 1e-12 * std::abs(i.mean) ? "0" : fmt(half, 2));
}

std::string ratio_text(const std::map<std::string, std::vector<double>>& by_method,
                       const char* method) {
  if (!by_method.count(method) || !by_method.count("heun")) return "n/a";
  return fmt(mean(by_method.at(method)) / mean(by_method.at("heun")), 3);
}

std::string study_title(const std::vector<std::string>& key) {
  return key[1] + ", " + key[0] + (key.size() == 3 ? ", " + key[2] : "");
}

// One cell of the map over omega_n Ts and zeta: Table I's ratios there.
struct MapCell {
  double omega_Ts, zeta, euler_ratio, rk4_ratio, heun_rms;
};

// The ratios over omega_n Ts and the damping ratio zeta, each cell labelled
// with its Euler / Heun ratio, and the cell closest to the paper's pair of
// ratios (relative distance, both ratios alike). Drawn when the study has
// two or more values of each.
void damping_map(Context& c, const std::string& title, const std::vector<MapCell>& cells,
                 int index) {
  std::set<double> frequencies, dampings;
  for (const MapCell& m : cells) frequencies.insert(m.omega_Ts), dampings.insert(m.zeta);
  if (frequencies.size() < 2 || dampings.size() < 2) return;
  const double paper_euler = kPaperTableOne.at("euler") / kPaperTableOne.at("heun");
  const double paper_rk4 = kPaperTableOne.at("rk4") / kPaperTableOne.at("heun");
  const auto distance = [&](const MapCell& m) {
    return std::hypot(m.euler_ratio / paper_euler - 1.0, m.rk4_ratio / paper_rk4 - 1.0);
  };
  const MapCell* closest = nullptr;
  std::vector<double> x, y, euler, rk4;
  Rows rows;
  for (const MapCell& m : cells) {
    if (!std::isfinite(distance(m))) continue;
    // A cell where Euler-Heun itself loses the reference says nothing of Table I.
    const bool tracks = m.heun_rms <= 2.0 * kPaperTableOne.at("heun");
    if (tracks && (!closest || distance(m) < distance(*closest))) closest = &m;
    x.push_back(m.omega_Ts), y.push_back(m.zeta), euler.push_back(m.euler_ratio);
    rk4.push_back(m.rk4_ratio);
    rows.push_back({fmt(m.omega_Ts), fmt(m.zeta), fmt(m.euler_ratio, 3), fmt(m.rk4_ratio, 3),
                    fmt(m.heun_rms, 3)});
  }
  if (x.empty()) return;
  const std::string name = "dm" + std::to_string(index);
  const std::string script =
      "set termoption noenhanced\nset grid\nunset key\nset logscale y\nset logscale cb\n"
      "set xlabel 'omega_n Ts (-)'\nset ylabel 'damping ratio zeta (-)'\n"
      "set cblabel 'Euler / Euler-Heun'\nset offsets 0.05, 0.05, 0, 0\nset title " +
      gnuplot_quote(title + ": Euler / Euler-Heun (colour) and RK4 / Euler-Heun; the paper: " +
                    fmt(paper_euler, 3) + " and " + fmt(paper_rk4, 3)) +
      "\n" + data_block_text({name, {x, y, euler, rk4}}) + "plot $" + name +
      " using 1:2:3 with points pt 5 ps 4 palette, $" + name +
      " using 1:2:(sprintf('%.2f / %.2f', $3, $4)) with labels offset 0,1.6 font ',9'\n";
  add_figure(c, "damping_map_" + std::to_string(index), script, 900, 560,
             title + ": Table I's ratios over omega_n Ts and zeta.");
  const std::string paper_heun = fmt(kPaperTableOne.at("heun"), 4);
  if (!closest) {
    c.doc.paragraph("In no cell does Euler-Heun track within twice the paper's " + paper_heun +
                    " rad/s.");
  } else {
    const bool within = closest->heun_rms >= 0.5 * kPaperTableOne.at("heun");
    c.doc.paragraph("Of the cells where Euler-Heun tracks within twice the paper's " + paper_heun +
                    " rad/s, the closest to the paper's ratios (" + fmt(paper_euler, 3) + " and " +
                    fmt(paper_rk4, 3) + ") is omega_n Ts " + fmt(closest->omega_Ts) + ", zeta " +
                    fmt(closest->zeta) + ": Euler / Heun " + fmt(closest->euler_ratio, 3) +
                    ", RK4 / Heun " + fmt(closest->rk4_ratio, 3) + ", Euler-Heun RMS " +
                    fmt(closest->heun_rms, 3) + " rad/s" +
                    (within ? "." : ", below half the paper's."));
  }
  c.doc.table({"omega_n Ts (-)", "zeta (-)", "Euler / Heun", "RK4 / Heun", "Euler-Heun (rad/s)"},
              rows);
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
  std::map<std::vector<std::string>, double> sampling_time, damping;
  for (const ClosedLoopRecord& run : c.results.runs) {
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
      damping[key] = std::stod(fmt(zeta, 2));  // the curve's zeta, as its label rounds it
    }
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
  std::map<std::pair<std::string, std::string>, std::vector<MapCell>> maps;
  for (const auto& [key, by_stiffness] : studies) {
    std::vector<double> x, euler, heun, rk4, euler_ratio, rk4_ratio;
    Rows rows;
    std::string crossing;
    double previous_x = std::nan(""), previous_ratio = std::nan("");
    for (const auto& [omega_Ts, by_method] : by_stiffness) {
      const ByMethod& methods = by_method;  // a lambda may not capture a structured binding
      const auto mean_of = [&methods](const char* m) {
        return methods.count(m) ? mean(methods.at(m)) : std::nan("");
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
      if (damping.count(key)) {
        maps[{key[0], key[1]}].push_back(
            {omega_Ts, damping.at(key), euler_ratio.back(), rk4_ratio.back(), heun.back()});
      }
    }
    const std::string name = "st" + std::to_string(figure);
    std::string script = "set termoption noenhanced\nset grid\nset key below\n" +
                         data_block_text({name, {x, euler, heun, rk4, euler_ratio, rk4_ratio}}) +
                         "set multiplot layout 1,2 title " + gnuplot_quote(study_title(key)) +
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
               study_title(key) + ": Table I's errors and ratios against omega_n Ts.");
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
  int map = 0;
  for (const auto& [key, cells] : maps) damping_map(c, key.second + ", " + key.first, cells, map++);
}

}  // namespace

void table_one(Context& c) {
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

}  // namespace hst::report::detail
