// The verdicts (results/verdict.hpp's rule, docs/results.md "The verdict"):
// per scenario, one on the nominal plant and one over the random plant
// draws, each on the runs its configurations share; the first screen that
// opens the page; and the figure of tracking error against suboptimality
// that says whether the solver or the formulation decides.
#include <algorithm>
#include <cmath>
#include <set>

#include "reports/gnuplot.hpp"
#include "reports/report_page.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

verdict::Run run_of(const ClosedLoopRecord& run) {
  namespace k = schema::summary;
  return {
      .error = summary_number(run, k::kRmsErrorSettled),
      .ok = run.status == schema::status::kOk,
      .deadline_misses = static_cast<int>(std::max(0.0, summary_number(run, k::kDeadlineMisses))),
      .chatter = summary_number(run, k::kChatter) == 1.0,
      .suboptimality = summary_number(run, k::kSuboptimalityMedian),
      .solve_times = run.trajectory.numbers(schema::trajectory::kSolveTime)};
}

// The same plant is the same parameter values, whatever draw or experiment
// produced them; with the sensor seed, the same run.
verdict::RunKey key_of(const ClosedLoopRecord& run) {
  const Json& resolved = at(run.record, schema::key::kResolved);
  return {at(resolved, schema::resolved::kPlantParameterValues).dump(), run.seed};
}

// What the controller optimises: two solvers of the same OCP share it.
std::string formulation_of(const ClosedLoopRecord& run) {
  namespace r = schema::resolved;
  const Json& resolved = at(run.record, schema::key::kResolved);
  std::string text;
  for (const char* key :
       {r::kHorizon, r::kSamplingTime, r::kDiscretisation, r::kCost, r::kModelParameterValues}) {
    text += at(resolved, key).dump();
    text += ";";
  }
  return text;
}

std::vector<verdict::Candidate> candidates_of(const ResultsFolder& results,
                                              const std::string& scenario,
                                              const std::map<std::string, std::string>& same_as,
                                              bool drawn) {
  std::vector<verdict::Candidate> out;
  std::map<std::string, std::size_t> index;
  for (const ClosedLoopRecord& run : results.runs) {  // in the campaign's order
    if (run.scenario != scenario || run.draw().empty() == drawn ||
        same_as.count(run.configuration()) || !run.record.contains(schema::key::kSummary)) {
      continue;
    }
    const auto [it, added] = index.emplace(run.configuration(), out.size());
    if (added) out.push_back({run.configuration(), {}, formulation_of(run)});
    out[it->second].runs.emplace(key_of(run), run_of(run));  // a repeat keeps the first
  }
  return out;
}

std::string with_interval(const verdict::Interval& i, bool time = false) {
  const auto f = [&](double v) { return time ? fmt_time(v) : fmt(v); };
  if (!std::isfinite(i.mean)) return "";
  if (!std::isfinite(i.low)) return f(i.mean);
  return f(i.mean) + " [" + f(i.low) + ", " + f(i.high) + "]";
}

std::string names(const std::vector<std::string>& list) {
  std::string out;
  for (const std::string& name : list) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::vector<std::string> top_group(const verdict::Verdict& v) {
  std::vector<std::string> out;
  for (const verdict::Ranked& r : v.ranked) {
    if (r.top) out.push_back(r.name);
  }
  return out;
}

std::string runs_phrase(const verdict::Verdict& v, bool drawn) {
  std::set<std::string> plants;
  std::set<unsigned> seeds;
  for (const verdict::RunKey& key : v.shared) plants.insert(key.plant), seeds.insert(key.seed);
  return std::to_string(v.shared.size()) + " shared run" + (v.shared.size() == 1 ? "" : "s") +
         " (" +
         (drawn ? std::to_string(plants.size()) + " random plants, " : "the nominal plant, ") +
         std::to_string(seeds.size()) + " sensor seed" + (seeds.size() == 1 ? "" : "s") + ")";
}

// The first configuration that beats the optimum in full, the others in a
// list, the conclusion once.
std::string formulation_text(const std::vector<verdict::BeatsOptimum>& beats,
                             const verdict::Verdict& v, const std::string& unit) {
  const auto suboptimality = [&](const std::string& name) {
    for (const verdict::Ranked& r : v.ranked) {
      if (r.name == name) return r.suboptimality;
    }
    return std::nan("");
  };
  const verdict::BeatsOptimum& b = beats.front();
  std::string text = b.above + "'s solves stay above the optimum of each step's OCP (median " +
                     fmt(suboptimality(b.above)) + " relative), yet it ";
  if (b.tracks_better) {
    text += "tracks better than " + b.optimum + ", which reaches it: paired difference " +
            with_interval(b.difference) + " " + unit + " over " + std::to_string(b.difference.n) +
            " runs";
  }
  if (b.keeps_more) {
    text += std::string(b.tracks_better ? ", and it " : "") + "keeps the reference on more runs (" +
            std::to_string(b.above_not_ok) + " not ok against " + std::to_string(b.optimum_not_ok) +
            " for " + b.optimum + ")";
  }
  text += ".";
  if (beats.size() > 1) {
    std::string others;
    for (std::size_t i = 1; i < beats.size(); ++i) {
      others += (others.empty() ? "" : "; ") + beats[i].above + " (median " +
                fmt(suboptimality(beats[i].above)) + ", " + with_interval(beats[i].difference) +
                (beats[i].keeps_more ? ", fewer runs not ok" : "") + ")";
    }
    text += " So do, by the same test: " + others + ".";
  }
  return text +
         " On this cost function and horizon the optimum is not the best controller: this is a "
         "property of the formulation, not of the solvers.";
}

// At most four names, then how many more: the first screen stays one screen.
std::string first_names(const std::vector<std::string>& list) {
  constexpr std::size_t kShown = 4;
  if (list.size() <= kShown) return names(list);
  return names({list.begin(), list.begin() + kShown}) + " and " +
         std::to_string(list.size() - kShown) + " more";
}

// Several formulations at the optimum (configs/formulation.yaml): the best
// of them, the calmest and safest, and the best against the most accurate
// configuration above the optimum, paired.
std::string formulations_text(const verdict::Formulations& f, const verdict::Verdict& v,
                              const std::string& unit) {
  const std::string n = std::to_string(v.shared.size());
  const verdict::Ranked& best = *f.best;
  std::string text =
      "Formulations at the optimum (" + std::to_string(f.formulations) + " formulations, " +
      std::to_string(f.count) + " configurations): " + best.name + " tracks best, " +
      with_interval(best.error) + " " + unit + ", " + std::to_string(best.chattering) + " of " + n +
      " runs chattering, " + std::to_string(best.not_ok) + " not ok, median solve " +
      fmt_time(best.median_time.mean) + ". Fewest chattering (" +
      std::to_string(f.fewest_chattering) + " of " + n + "): " + first_names(f.calmest) +
      "; fewest not ok (" + std::to_string(f.fewest_not_ok) + "): " + first_names(f.safest) + ".";
  if (!f.above) return text;
  const verdict::Interval& d = f.above_minus_best;
  text += " The most accurate configuration above the optimum, " + f.above->name + " (median " +
          "suboptimality " + fmt(f.above->suboptimality) + ", median solve " +
          fmt_time(f.above->median_time.mean) + "), minus " + best.name + ": " + with_interval(d) +
          " " + unit + " over " + std::to_string(d.n) + (d.n == 1 ? " run: " : " runs: ");
  if (!d.excludes_zero()) return text + "they cannot be told apart at 95 %.";
  return text + (d.high < 0.0 ? f.above->name : best.name) + " tracks better.";
}

// Tracking error against median suboptimality, one numbered point per
// configuration (the numbers are keyed in the table below it).
void suboptimality_figure(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v) {
  std::vector<double> x, y, low, high, number;
  for (std::size_t i = 0; i < v.ranked.size(); ++i) {
    const verdict::Ranked& r = v.ranked[i];
    if (!std::isfinite(r.suboptimality) || !std::isfinite(r.error.mean)) continue;
    x.push_back(std::max(r.suboptimality, 1e-12));
    y.push_back(r.error.mean);
    low.push_back(std::isfinite(r.error.low) ? r.error.low : r.error.mean);
    high.push_back(std::isfinite(r.error.high) ? r.error.high : r.error.mean);
    number.push_back(static_cast<double>(i + 1));
  }
  if (x.size() < 2) return;
  std::string block = "so_" + s.anchor;
  std::replace(block.begin(), block.end(), '-', '_');  // a gnuplot name
  std::string script =
      "set termoption noenhanced\nset grid\nset logscale x\nunset key\n"
      "set xlabel 'median suboptimality of the closed-loop solves, (J - J*)/|J*| "
      "(1e-12 and below at 1e-12)'\nset ylabel 'RMS error after settling (" +
      s.unit + ")'\nset title " + gnuplot_quote(s.scenario) + "\n" +
      data_block_text({block, {x, y, low, high, number}}) + "plot $" + block +
      " using 1:2:3:4 with yerrorbars pt 7 ps 1.1 lc rgb '#1f77b4', $" + block +
      " using 1:2:(sprintf('%d', $5)) with labels offset 1,0.6 font ',9'\n";
  add_figure(c, "suboptimality_" + s.anchor, script, 900, 480,
             s.scenario +
                 ": tracking error (mean, 95 % interval) against how far each configuration's "
                 "solves stay from the optimum; points are numbered as the verdict table's rows.");
}

void one_verdict(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v, bool drawn) {
  c.doc.paragraph(std::string(drawn ? "Over the random plants" : "On the nominal plant") +
                  ": computed on " + runs_phrase(v, drawn) + ".");
  if (v.shared.size() < 2) {
    c.doc.note(
        "One run per configuration: no interval can be given, so no difference can be shown and "
        "every configuration that meets the targets is in the top group. Run more seeds.");
  }
  if (v.recommended < 0) {
    c.doc.paragraph("No configuration meets both targets on these runs.");
  } else {
    const verdict::Ranked& best = v.ranked.front();
    const verdict::Ranked& pick = v.ranked[static_cast<std::size_t>(v.recommended)];
    std::vector<std::string> others, cheap;
    for (const verdict::Ranked& r : v.ranked) {
      if (r.top && r.name != pick.name) others.push_back(r.name);
      if (r.time_tie && r.name != pick.name) cheap.push_back(r.name);
    }
    std::string text = "Recommended: " + pick.name + " (RMS error after settling " +
                       with_interval(pick.error) + " " + s.unit + ", median solve " +
                       with_interval(pick.median_time, true) + "). The most accurate is " +
                       best.name + ".";
    if (!others.empty()) {
      text += " It cannot be told apart at 95 % from " + names(others) +
              " (the top group); it is the cheapest of them";
      text += cheap.empty() ? "." : ", as cheap within noise as " + names(cheap) + ".";
    }
    c.doc.paragraph(text);
  }
  const std::vector<verdict::BeatsOptimum> beats = verdict::beats_optimum(v);
  if (!beats.empty()) c.doc.paragraph(formulation_text(beats, v, s.unit));
  const verdict::Formulations f = verdict::formulations(v);
  if (f.formulations >= 2) c.doc.paragraph(formulations_text(f, v, s.unit));
  Rows rows;
  int rank = 0;
  for (const verdict::Ranked& r : v.ranked) {
    rows.push_back({std::to_string(++rank), r.name, with_interval(r.error),
                    &r == &v.ranked.front() ? "" : with_interval(r.versus_best),
                    with_interval(r.median_time, true), with_interval(r.p99_time, true),
                    fmt(r.suboptimality), std::to_string(r.not_ok), std::to_string(r.chattering),
                    r.meets ? "yes" : "no", r.top ? "yes" : ""});
  }
  const std::string unit = " (" + s.unit + ")";
  c.doc.table(
      {"#", "configuration", "RMS error settled" + unit + " [95 %]",
       "minus the most accurate [95 %]", "median solve [95 %]", "p99 solve [95 %]",
       "median suboptimality", "runs not ok", "runs that chatter", "meets targets", "top group"},
      rows);
  if (!v.unranked.empty()) {
    std::string listed;
    for (const auto& [name, held] : v.unranked) {
      listed += (listed.empty() ? "" : "; ") + name + " (" + std::to_string(held) + ")";
    }
    c.doc.paragraph("Not ranked, as they lack some of the " + std::to_string(v.shared.size()) +
                    " shared runs (other plants or seeds; the shared runs each has): " + listed +
                    ".");
  }
  if (!drawn) suboptimality_figure(c, s, v);
}

// The first screen's findings of one verdict: who loses the reference,
// chatters, or beats the optimum.
std::vector<std::string> findings(const verdict::Verdict& v) {
  std::vector<std::string> out;
  const std::string n = std::to_string(v.shared.size());
  std::vector<std::string> lost, chatter, beat;
  for (const verdict::Ranked& r : v.ranked) {
    if (r.not_ok > 0) lost.push_back(r.name + " " + std::to_string(r.not_ok) + "/" + n);
    if (r.chattering > 0) chatter.push_back(r.name + " " + std::to_string(r.chattering) + "/" + n);
  }
  for (const verdict::BeatsOptimum& b : verdict::beats_optimum(v)) beat.push_back(b.above);
  if (!lost.empty()) out.push_back("runs not ok: " + first_names(lost));
  if (!chatter.empty()) out.push_back("chatter: " + first_names(chatter));
  if (!beat.empty()) {
    out.push_back("better than the verified optimum, a property of the formulation: " +
                  first_names(beat));
  }
  return out;
}

std::string verdict_line(const ScenarioVerdict& s, const verdict::Verdict& v, bool drawn) {
  std::string text = s.scenario + (drawn ? ", random plants: " : ": ");
  if (v.recommended < 0) return text + "no configuration meets the targets";
  const verdict::Ranked& pick = v.ranked[static_cast<std::size_t>(v.recommended)];
  const std::vector<std::string> top = top_group(v);
  text += pick.name + " (" + with_interval(pick.error) + " " + s.unit + ", " +
          fmt_time(pick.median_time.mean) + " median)";
  if (top.size() > 1) text += "; top group of " + std::to_string(top.size());
  return text + "; " + std::to_string(v.shared.size()) + " shared run" +
         (v.shared.size() == 1 ? "" : "s");
}

}  // namespace

std::vector<ScenarioVerdict> verdicts_of(const ResultsFolder& results,
                                         const ReportOptions& options) {
  std::vector<ScenarioVerdict> out;
  for (const std::string& scenario : scenarios_of(results)) {
    ScenarioVerdict s;
    s.scenario = scenario;
    s.unit = unit_of(results, scenario);
    s.anchor = "verdict-" + std::to_string(out.size());
    s.same_as = repeated_configurations(results, scenario);
    const double target = s.unit == "N m" ? options.torque_target : options.velocity_target;
    s.nominal = verdict::decide(candidates_of(results, scenario, s.same_as, false), target);
    s.robust = verdict::decide(candidates_of(results, scenario, s.same_as, true), target);
    out.push_back(std::move(s));
  }
  return out;
}

void first_screen(Context& c) {
  c.doc.section("verdict", "Verdict");
  c.doc.paragraph(
      "Per scenario: the recommendation (the cheapest configuration that cannot be told apart at "
      "95 % from the most accurate, on the runs all share), then what changes a decision. Each "
      "line links to its section; docs/results.md gives the rule.");
  std::vector<Document::LinkedLine> lines;
  for (const ScenarioVerdict& s : c.verdicts) {
    for (const auto* v : {&s.nominal, &s.robust}) {
      if (v->ranked.empty()) continue;
      lines.push_back({verdict_line(s, *v, v == &s.robust), s.anchor});
      for (const std::string& finding : findings(*v)) lines.push_back({finding, s.anchor, true});
    }
  }
  c.doc.linked_list(lines);
}

void verdict_tables(Context& c, const ScenarioVerdict& s) {
  if (!s.nominal.ranked.empty()) one_verdict(c, s, s.nominal, false);
  if (!s.robust.ranked.empty()) one_verdict(c, s, s.robust, true);
}

}  // namespace hst::report::detail
