#include "reports/open_loop_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

namespace col = schema::open_loop;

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

// The columns that key the rows of the summary and of the ratios.
struct KeyColumns {
  explicit KeyColumns(const Table& t)
      : set(t.texts(col::kProblemSet)),
        start(t.texts(col::kStart)),
        profile(t.texts(col::kProfile)),
        controller(t.texts(col::kController)) {}
  std::vector<std::string> set, start, profile, controller;
};

// Success rates and times: a row per set, start and controller, a column
// per tolerance profile.
void add_profile_tables(const Table& s, const KeyColumns& key_of, OpenLoopView& view) {
  const auto& [set, start, profile, controller] = key_of;
  const auto rate = s.numbers(col::kSuccessRate), sgm = s.numbers(col::kShiftedGeometricMean),
             instances = s.numbers(col::kInstances);
  std::map<std::vector<std::string>, std::map<std::string, std::pair<double, double>>> table;
  for (std::size_t i = 0; i < s.size(); ++i) {
    table[{set[i], start[i], controller[i], fmt(instances[i])}][profile[i]] = {rate[i], sgm[i]};
  }
  for (const auto& [key, by_profile] : table) {
    std::vector<std::string> a = key, b = key;
    for (const schema::ToleranceProfile& p : schema::kToleranceProfiles) {
      const auto it = by_profile.find(p.name);
      a.push_back(it == by_profile.end() ? "n/a" : percent(it->second.first, 3));
      b.push_back(it == by_profile.end() ? "n/a" : time_with_penalties(it->second, key[3]));
    }
    view.success.push_back(a);
    view.speed.push_back(b);
  }
}

// Claims of convergence and what the framework's check made of them
// (qpbenchmark's correct rate), and the results above the best known cost.
void add_claims(const Table& s, const KeyColumns& key_of, OpenLoopView& view) {
  const auto& [set, start, profile, controller] = key_of;
  const auto instances = s.numbers(col::kInstances), claimed = s.numbers(col::kClaimed),
             verified = s.numbers(col::kVerified), correct = s.numbers(col::kCorrectRate),
             minima = s.numbers(col::kLocalMinima), premature = s.numbers(col::kPrematureStops);
  for (std::size_t i = 0; i < s.size() && !claimed.empty(); ++i) {
    if (profile[i] != schema::kShownProfile) continue;  // the same in every profile
    view.claims.push_back({set[i], start[i], controller[i], fmt(instances[i]), fmt(claimed[i]),
                           fmt(verified[i]),
                           std::isfinite(correct[i]) ? percent(correct[i], 3) : "n/a",
                           fmt(minima[i]), fmt(premature[i])});
  }
}

// Dolan-More: the fraction of instances solved within tau times the best.
void add_performance_profiles(const Table& p, OpenLoopView& view) {
  const auto& [set, start, profile, controller] = KeyColumns(p);
  const auto ratio = p.numbers(col::kRatio);
  std::map<std::string, std::map<std::string, std::vector<double>>> curves;  // panel -> controller
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (profile[i] != schema::kShownProfile) continue;
    curves[set[i] + " (" + start[i] + " start)"][controller[i]].push_back(ratio[i]);
  }
  for (const auto& [title, by_controller] : curves) {
    ProfilePanel panel{title, {}};
    for (const auto& [name, values] : by_controller) {
      std::vector<double> solved;
      for (double v : values) {
        if (!std::isfinite(v)) continue;
        solved.push_back(v);
        // Starting left of tau = 1, so that the best curve is not on the frame.
        view.tau_max = std::max(view.tau_max, v * 1.5);
      }
      std::sort(solved.begin(), solved.end());
      ProfileCurve curve{name, {1.0}, {0.0}, solved.empty()};
      for (std::size_t i = 0; i < solved.size(); ++i) {
        curve.tau.push_back(solved[i]);
        curve.fraction.push_back(static_cast<double>(i + 1) / values.size());
      }
      panel.curves.push_back(std::move(curve));
    }
    view.panels.push_back(std::move(panel));
  }
}

}  // namespace

OpenLoopView collect_open_loop(const ResultsFolder& results) {
  OpenLoopView view;
  const Table& s = results.open_loop_summary;
  view.has_problem_sets = s.size() > 0;
  if (!view.has_problem_sets) return view;
  const KeyColumns key_of(s);
  add_profile_tables(s, key_of, view);
  add_claims(s, key_of, view);
  add_performance_profiles(results.performance_ratios, view);
  return view;
}

void plot_open_loop(Context& c, const OpenLoopView& view) {
  if (view.panels.empty()) return;
  PlotScript script({"grid", "key below", "logscale x 2", "xlabel 'tau (time / best time)'",
                     "ylabel 'fraction of instances'", "yrange [0:1.02]"});
  script.set("multiplot layout 1," + std::to_string(view.panels.size()))
      .set("xrange [0.9:" + fmt(view.tau_max, 6) + "]");
  int k = 0;
  for (const ProfilePanel& panel : view.panels) {
    std::vector<std::string> series;
    for (std::size_t index = 0; index < panel.curves.size(); ++index) {
      const ProfileCurve& curve = panel.curves[index];
      const std::string name = "pp" + std::to_string(k++);
      script.data({name, {curve.tau, curve.fraction}});
      series.push_back(
          "$" + name + " using 1:2 with steps lw 1.5" + series_style(index) +
          title(curve.solved_none ? curve.controller + " (solved none)" : curve.controller));
    }
    script.set("title " + gnuplot_quote(panel.title)).plot(series);
  }
  script.line("unset multiplot");
  add_figure(c, "performance_profiles", script.text(), 1100, 520,
             "Dolan-More performance profiles, medium profile (suboptimality within 1e-6): the "
             "fraction of instances each controller solves within tau times the fastest "
             "successful controller's time.");
}

void write_open_loop(Context& c, const OpenLoopView& view) {
  if (!view.has_problem_sets) {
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
  const std::vector<std::string> header = {"problem set", "start",  "controller", "instances",
                                           "high",        "medium", "low"};
  c.doc.subsection("Success rate per tolerance profile");
  c.doc.table(header, view.success);
  c.doc.subsection("Shifted geometric mean of solve time");
  c.doc.table(header, view.speed);
  if (!view.claims.empty()) {
    c.doc.subsection("Verified convergence");
    c.doc.paragraph(
        "A claim of convergence stands when no step along the projected-gradient or the "
        "projected Newton arc from the returned point lowers J by more than 1e-9 |J| "
        "(docs/solvers.md); a refuted claim is the status not_converged. Results above the best "
        "known cost (by more than 1e-8) are local minima when a local solve from them finds "
        "nothing lower, else premature stops.");
    c.doc.table({"problem set", "start", "controller", "instances", "claimed converged", "verified",
                 "correct rate", "local minima", "premature stops"},
                view.claims);
  }
  plot_open_loop(c, view);
}

}  // namespace hst::report::detail
