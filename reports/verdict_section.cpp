#include "reports/verdict_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "reports/embedded_section.hpp"
#include "reports/target_loop_section.hpp"
#include "results/run_identity.hpp"
#include "results/schema.hpp"

namespace hst::report::detail {
namespace {

using verdict::Criterion;
using verdict::index;

verdict::Run run_of(const ClosedLoopRecord& run) {
  const record::ClosedLoopSummary& s = run.summary;
  return {.error = s.rms_error_settled,
          .cost = s.closed_loop_cost,
          .ok = run.status == schema::status::kOk,
          .deadline_misses = std::max(0, s.deadline_misses),
          .chatter = s.chatter == 1,
          .suboptimality = s.suboptimality_median,
          .below_reference = std::max(0, s.below_reference_steps),
          .median_time = s.cpu_or_wall(s.solve_cpu_time_median_s, s.solve_time_median_s),
          .p999_time = s.cpu_or_wall(s.solve_cpu_time_p999_s, s.solve_time_max_s),
          .max_time = s.cpu_or_wall(s.solve_cpu_time_max_s, s.solve_time_max_s),
          .max_iterations = std::max(0, s.max_iterations),
          .motor_displacement = s.mean_motor_displacement_settled,
          .mean_pressure = s.mean_pressure_settled_Pa};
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

// Without sensor noise a run repeats exactly, whatever its seed.
bool noise_free(const ClosedLoopRecord& run) {
  return resolved_number(run, schema::resolved::kSensorSigmaDp) == 0.0 &&
         resolved_number(run, schema::resolved::kSensorSigmaOmega) == 0.0;
}

struct Candidates {
  std::vector<verdict::Candidate> list;
  bool noise_free = true;
};

Candidates candidates_of(const ResultsFolder& results, const std::string& scenario,
                         const std::map<std::string, std::string>& same_as, bool drawn) {
  Candidates out;
  std::map<std::string, std::size_t> index;
  for (const ClosedLoopRecord& run : results.runs) {  // in the campaign's order
    if (run.scenario != scenario || run.draw().empty() == drawn ||
        same_as.count(run.configuration()) || !run.has_summary) {
      continue;
    }
    const auto [it, added] = index.emplace(run.configuration(), out.list.size());
    if (added) out.list.push_back({run.configuration(), {}, formulation_of(run)});
    out.list[it->second].runs.emplace(key_of(run), run_of(run));  // a repeat keeps the first
    out.noise_free = out.noise_free && noise_free(run);
  }
  return out;
}

// The campaign's `verdict:` block as the manifest resolved it
// (config/verdict_rules_file.hpp); the defaults for an older folder.
verdict::Rules rules_of(const ResultsFolder& results, double target) {
  verdict::Rules rules;
  rules.target = target;
  namespace v = schema::verdict_rules;
  const Json& block = at(at(results.manifest, schema::key::kConfig), schema::key::kVerdict);
  if (json_text(at(block, v::kCriterion)) == criterion_key(Criterion::kTracking)) {
    rules.primary = Criterion::kTracking;
  }
  for (const Criterion k : verdict::kCriteria) {
    const Json& margin = at(at(block, v::kMargins), criterion_key(k));
    if (number(at(margin, v::kAbsolute)) > 0.0) {
      rules.margins[index(k)] = {number(at(margin, v::kAbsolute)), false};
    } else if (number(at(margin, v::kRelative)) > 0.0) {
      rules.margins[index(k)] = {number(at(margin, v::kRelative)), true};
    }
  }
  return rules;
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

std::string evidence_note(const verdict::Verdict& v) {
  switch (v.evidence) {
    case verdict::Evidence::kDeterministic:
      return "One plant without sensor noise: every run repeats exactly, so the comparisons "
             "are exact differences, with no interval.";
    case verdict::Evidence::kOneRun:
      return "One run: no statistical claim is made, and no configuration is recommended.";
    case verdict::Evidence::kTooFew:
      return std::to_string(v.shared.size()) + " runs, fewer than " +
             std::to_string(verdict::Rules::kMinRuns) +
             ": no statistical claim is made, and no configuration is recommended.";
    default:
      return "";
  }
}

std::string criterion_value(const verdict::Ranked& r, Criterion k, const std::string& unit) {
  return with_interval(r.mean[index(k)]) + (k == Criterion::kTracking ? " " + unit : "");
}

// The criterion's margin as the campaign set it: "5 % of the best" or an amount.
std::string margin_text(const verdict::Verdict& v, Criterion k, const std::string& unit) {
  const verdict::Margin& m = v.rules.margins[index(k)];
  if (m.relative) return percent(m.value) + " of the best";
  return fmt(m.value) + (k == Criterion::kTracking ? " " + unit : "");
}

// "by closed-loop cost (margin 5 % of the best): X (cost ..., error ...)".
std::string pick_text(const verdict::Verdict& v, Criterion k, const std::string& unit) {
  const verdict::Choice& choice = v.of(k);
  const std::string by = std::string("by ") + criterion_title(k);
  if (choice.no_finite_value) {
    return by + ": none, since no configuration that meets the targets has a finite " +
           criterion_title(k) +
           " on every shared run (runs without it, or a value that overflowed)";
  }
  if (choice.best < 0) return by + ": no configuration meets the targets";
  if (choice.recommended < 0) {
    return by + ": no claim on " + std::to_string(v.shared.size()) + " run" +
           (v.shared.size() == 1 ? "" : "s") + " (lowest: " + v.ranked[choice.best].name + ")";
  }
  const verdict::Ranked& r = v.ranked[choice.recommended];
  return by + " (margin " + margin_text(v, k, unit) + "): " + r.name + " (cost " +
         fmt(r.mean[index(Criterion::kClosedLoopCost)].mean) + ", error " +
         fmt(r.mean[index(Criterion::kTracking)].mean) + " " + unit + ", " +
         fmt_time(r.median_time) + " median solve)";
}

// The two recommendations when they differ, in the rig's quantities, with
// the paired differences on the shared runs and each criterion's margin.
std::string trade_off_text(const verdict::TradeOff& t, const std::string& unit) {
  const auto change = [](double fraction, const char* up, const char* down) {
    return percent(std::abs(fraction)) + " " + (fraction >= 0.0 ? up : down);
  };
  return t.tracking->name + " tracks " + with_interval(t.error_gain) + " " + unit +
         " better than " + t.cost->name + " (paired over " + std::to_string(t.error_gain.n) +
         " runs; margin " + fmt(t.error_margin) + " " + unit +
         "), at a mean motor displacement of " + fmt(t.tracking->motor_displacement) + " against " +
         fmt(t.cost->motor_displacement) + " and " + change(t.pressure_increase, "more", "less") +
         " mean pressure: " + change(t.cost_increase, "higher", "lower") + " closed-loop cost (" +
         with_interval(t.cost_excess) + "; margin " + fmt(t.cost_margin) + ")";
}

std::string class_text(const verdict::Comparison& x) {
  switch (x.verdict) {
    case verdict::Class::kBest:
      return "best";
    case verdict::Class::kEquivalent:
      return "equivalent";
    case verdict::Class::kWorse:
      return "worse";
    case verdict::Class::kUndetermined:
      return x.runs_to_decide > 0
                 ? "undetermined (about " + std::to_string(x.runs_to_decide) + " runs would decide)"
                 : "undetermined";
    default:
      return "fails targets";
  }
}

std::string rate_text(const verdict::Rate& r) {
  return std::to_string(r.k) + "/" + std::to_string(r.n) + " [" + fmt(r.low, 2) + ", " +
         fmt(r.high, 2) + "]";
}

std::string beats_text(const verdict::BeatsOptimum& b, const std::string& unit) {
  const bool tracking = b.criterion == Criterion::kTracking;
  return b.above + "'s solves stay above the optimum of its OCP, yet by " +
         criterion_title(b.criterion) + " it does better than " + b.optimum +
         ", the same OCP at its optimum: paired difference " + with_interval(b.difference) +
         (tracking ? " " + unit : "") + " over " + std::to_string(b.difference.n) +
         " runs, beyond the margin " + fmt(b.margin) + "; runs not ok " +
         rate_text(b.above_not_ok) + " against " + rate_text(b.optimum_not_ok) +
         ". This is a property of the formulation, not of the solvers.";
}

// Tracking error against median suboptimality, one numbered point per
// configuration (the numbers are keyed in the table below it).
void plot_suboptimality(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v) {
  std::vector<double> x, y, low, high, number;
  for (std::size_t i = 0; i < v.ranked.size(); ++i) {
    const verdict::Interval& error = v.ranked[i].mean[index(Criterion::kTracking)];
    const double suboptimality = v.ranked[i].suboptimality;
    if (!std::isfinite(suboptimality) || !std::isfinite(error.mean)) continue;
    x.push_back(std::max(suboptimality, 1e-12));
    y.push_back(error.mean);
    low.push_back(std::isfinite(error.low) ? error.low : error.mean);
    high.push_back(std::isfinite(error.high) ? error.high : error.mean);
    number.push_back(static_cast<double>(i + 1));
  }
  if (x.size() < 2) return;
  const std::string block = gnuplot_name("so_" + s.anchor);
  PlotScript script({"grid", "logscale x"});
  script.line("unset key")
      .set(
          "xlabel 'median suboptimality of the closed-loop solves, (J - J*)/|J*| "
          "(1e-12 and below at 1e-12)'")
      .set("ylabel 'RMS error after settling (" + s.unit + ")'")
      .set("title " + gnuplot_quote(s.scenario))
      .data({block, {x, y, low, high, number}})
      .line("plot $" + block + " using 1:2:3:4 with yerrorbars pt 7 ps 1.1 lc rgb '#1f77b4', $" +
            block + " using 1:2:(sprintf('%d', $5)) with labels offset 1,0.6 font ',9'");
  add_figure(c, "suboptimality_" + s.anchor, script.text(), 900, 480,
             s.scenario +
                 ": tracking error (mean, 95 % interval) against how far each configuration's "
                 "solves stay from the optimum; points are numbered as the verdict table's rows.");
}

// Tracking against the closed-loop cost, one numbered point per
// configuration, with the front of those no other beats on both.
void plot_trade_off(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v) {
  std::vector<std::size_t> order;  // those meeting the targets: one far off would hide the rest
  for (std::size_t i = 0; i < v.ranked.size(); ++i) {
    const verdict::Ranked& r = v.ranked[i];
    if (r.meets && std::isfinite(r.mean[0].mean) && std::isfinite(r.mean[1].mean)) {
      order.push_back(i);
    }
  }
  if (order.size() < 2) return;
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return v.ranked[a].mean[0].mean < v.ranked[b].mean[0].mean; });
  std::vector<double> x, y, number, front_x, front_y;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : order) {
    const verdict::Ranked& r = v.ranked[i];
    x.push_back(r.mean[0].mean), y.push_back(r.mean[1].mean), number.push_back(i + 1.0);
    if (r.mean[1].mean < best) {
      best = r.mean[1].mean;
      front_x.push_back(r.mean[0].mean), front_y.push_back(r.mean[1].mean);
    }
  }
  const std::string block = gnuplot_name("to_" + s.anchor), front = block + "_front";
  PlotScript script({"grid", "key below", "xlabel 'closed-loop cost (mean over the shared runs)'"});
  script.set("ylabel 'RMS error after settling (" + s.unit + ")'")
      .set("title " + gnuplot_quote(s.scenario))
      .data({block, {x, y, number}})
      .data({front, {front_x, front_y}})
      .line("plot $" + block + " using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' notitle, $" +
            block + " using 1:2:(sprintf('%d', $3)) with labels offset 1,0.6 font ',9' notitle, $" +
            front + " using 1:2 with steps lw 2 dt 2 lc rgb 'black'" + title("Pareto front"));
  add_figure(c, "trade_off_" + s.anchor, script.text(), 900, 480,
             s.scenario +
                 ": tracking against the closed-loop cost of the configurations that meet "
                 "the targets, numbered as the verdict tables' rows; on the dashed front none is "
                 "beaten on both.");
}

std::string choice_text(const verdict::Verdict& v, Criterion k, const std::string& unit) {
  const verdict::Choice& choice = v.of(k);
  std::string text = pick_text(v, k, unit);
  if (choice.recommended < 0) return text + ".";
  text[0] = 'B';
  std::vector<std::string> equivalent, cheap;
  for (const verdict::Ranked& r : v.ranked) {
    if (r.versus_best[index(k)].verdict == verdict::Class::kEquivalent)
      equivalent.push_back(r.name);
  }
  for (int i : choice.as_cheap) {
    if (i != choice.recommended) cheap.push_back(v.ranked[i].name);
  }
  text += ". The best is " + v.ranked[choice.best].name + "; equivalent within the margin " +
          fmt(v.ranked[choice.best].versus_best[index(k)].margin) + ": " +
          (equivalent.empty() ? "none" : join(equivalent, ", ")) +
          ". The recommendation is the cheapest of these";
  return text + (cheap.empty() ? "." : ", as cheap (within 10 %) as " + join(cheap, ", ") + ".");
}

// The criteria, one row per configuration (numbered as the figures' points).
void criteria_table(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v) {
  const auto difference = [&](const verdict::Ranked& r, Criterion k) {
    const verdict::Comparison& x = r.versus_best[index(k)];
    if (x.verdict == verdict::Class::kBest || x.verdict == verdict::Class::kFailsTargets) {
      return class_text(x);
    }
    return with_interval(x.difference) + ", " + class_text(x);
  };
  Rows rows;
  int rank = 0;
  for (const verdict::Ranked& r : v.ranked) {
    rows.push_back(
        {std::to_string(++rank), r.name, criterion_value(r, Criterion::kClosedLoopCost, s.unit),
         difference(r, Criterion::kClosedLoopCost),
         criterion_value(r, Criterion::kTracking, s.unit), difference(r, Criterion::kTracking),
         fmt(r.motor_displacement), fmt(r.mean_pressure * 1e-5), rate_text(r.not_ok),
         std::to_string(r.chattering), r.meets ? "yes" : "no"});
  }
  c.doc.table(
      {"#", "configuration", "closed-loop cost [95 %]", "cost minus the best [95 %]",
       "RMS error settled (" + s.unit + ") [95 %]", "error minus the best [95 %]", "mean alpha_M",
       "mean dp (bar)", "runs not ok [95 %]", "runs that chatter", "meets targets"},
      rows);
}

// The cost of computing it: per-run solve CPU times, the tail, iterations
// and how far from the optimum, numbered as the criteria table.
void compute_table(Context& c, const verdict::Verdict& v) {
  const int pick = v.of(v.rules.primary).recommended;
  Rows rows;
  int rank = 0;
  for (const verdict::Ranked& r : v.ranked) {
    rows.push_back(
        {std::to_string(++rank), r.name, fmt_time(r.median_time),
         pick < 0 ? std::string() : with_interval(verdict::time_ratio(r, v.ranked[pick])),
         fmt_time(r.p999_time), fmt_time(r.max_time), std::to_string(r.max_iterations),
         r.below_reference > 0 ? "below J* on " + std::to_string(r.below_reference)
                               : fmt(r.suboptimality)});
  }
  c.doc.table({"#", "configuration", "median solve", "over the recommendation's [95 %]",
               "p99.9 solve", "max solve", "max iterations", "median suboptimality"},
              rows);
}

void one_verdict(Context& c, const ScenarioVerdict& s, const verdict::Verdict& v, bool drawn) {
  c.doc.paragraph(std::string(drawn ? "Over the random plants" : "On the nominal plant") +
                  ": computed on " + runs_phrase(v, drawn) + ".");
  if (const std::string note = evidence_note(v); !note.empty()) c.doc.note(note);
  for (const Criterion k : {v.rules.primary, Criterion(1 - index(v.rules.primary))}) {
    c.doc.paragraph(choice_text(v, k, s.unit));
  }
  if (const auto t = verdict::trade_off(v)) c.doc.paragraph(trade_off_text(*t, s.unit) + ".");
  for (const verdict::BeatsOptimum& b : verdict::beats_optimum(v)) {
    c.doc.paragraph(beats_text(b, s.unit));
  }
  criteria_table(c, s, v);
  compute_table(c, v);
  if (!v.unranked.empty()) {
    std::vector<std::string> listed;
    for (const auto& [name, held] : v.unranked) {
      listed.push_back(name + " (" + std::to_string(held) + ")");
    }
    c.doc.paragraph("Not ranked, as they lack some of the " + std::to_string(v.shared.size()) +
                    " shared runs (other plants or seeds; the shared runs each has): " +
                    join(listed, "; ") + ".");
  }
  if (!drawn) {
    plot_trade_off(c, s, v);
    plot_suboptimality(c, s, v);
  }
}

// At most four names, then how many more: the first screen stays one screen.
std::string first_names(const std::vector<std::string>& list) {
  constexpr std::size_t kShown = 4;
  if (list.size() <= kShown) return join(list, ", ");
  return join({list.begin(), list.begin() + kShown}, ", ") + " and " +
         std::to_string(list.size() - kShown) + " more";
}

// The first screen's findings of one verdict: who loses the reference,
// chatters, sits below the reference optimum or beats the optimum.
std::vector<std::string> findings(const verdict::Verdict& v, const std::string& unit) {
  std::vector<std::string> out, lost, chatter, below, beat;
  const std::string n = std::to_string(v.shared.size());
  for (const verdict::Ranked& r : v.ranked) {
    if (r.not_ok.k > 0) lost.push_back(r.name + " " + rate_text(r.not_ok));
    if (r.chattering > 0) chatter.push_back(r.name + " " + std::to_string(r.chattering) + "/" + n);
    if (r.below_reference > 0) below.push_back(r.name);
  }
  std::map<std::string, std::vector<std::string>> beaten_on;  // name -> criteria
  for (const verdict::BeatsOptimum& b : verdict::beats_optimum(v)) {
    if (!beaten_on.count(b.above)) beat.push_back(b.above);
    beaten_on[b.above].push_back(criterion_title(b.criterion));
  }
  for (std::string& name : beat) name += " (" + join(beaten_on.at(name), ", ") + ")";
  if (const auto t = verdict::trade_off(v))
    out.push_back("the trade-off: " + trade_off_text(*t, unit));
  if (!lost.empty()) out.push_back("runs not ok [95 %]: " + first_names(lost));
  if (!chatter.empty()) out.push_back("chatter: " + first_names(chatter));
  if (!below.empty()) out.push_back("steps below the reference optimum J*: " + first_names(below));
  if (!beat.empty()) {
    out.push_back("better than the same OCP's optimum, a property of the formulation: " +
                  first_names(beat));
  }
  return out;
}

std::string verdict_line(const ScenarioVerdict& s, const verdict::Verdict& v, bool drawn) {
  std::string text = s.scenario + (drawn ? ", random plants" : "") + ", " +
                     std::to_string(v.shared.size()) + " shared run" +
                     (v.shared.size() == 1 ? "" : "s");
  if (v.evidence == verdict::Evidence::kDeterministic) text += " (deterministic)";
  text += ": ";
  for (const Criterion k : {v.rules.primary, Criterion(1 - index(v.rules.primary))}) {
    text += pick_text(v, k, s.unit) + (k == v.rules.primary ? "; " : "");
  }
  return text;
}

}  // namespace

const char* criterion_key(Criterion k) {
  return k == Criterion::kTracking ? schema::verdict_rules::kTracking
                                   : schema::verdict_rules::kClosedLoopCost;
}

const char* criterion_title(Criterion k) {
  return k == Criterion::kTracking ? "tracking" : "closed-loop cost";
}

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

std::vector<ScenarioVerdict> collect_verdicts(const ResultsFolder& results,
                                              const ReportOptions& options) {
  std::vector<ScenarioVerdict> out;
  for (const std::string& scenario : scenarios_of(results)) {
    ScenarioVerdict s;
    s.scenario = scenario;
    s.unit = unit_of(results, scenario);
    s.anchor = "verdict-" + std::to_string(out.size());
    s.same_as = repeated_configurations(results, scenario);
    const double target = s.unit == "N m" ? options.torque_target : options.velocity_target;
    verdict::Rules rules = rules_of(results, target);
    for (const bool drawn : {false, true}) {
      const Candidates candidates = candidates_of(results, scenario, s.same_as, drawn);
      rules.deterministic = candidates.noise_free;
      (drawn ? s.robust : s.nominal) = verdict::decide(candidates.list, rules);
    }
    out.push_back(std::move(s));
  }
  return out;
}

void write_first_screen(Context& c) {
  c.doc.paragraph(
      "Per scenario, on the runs all its configurations share, the recommendation by each "
      "criterion: the closed-loop cost (the stage cost of eq. 10 / 29-30 at the true plant "
      "state with the scenario's weights, what the controllers are asked to minimise) and "
      "tracking (RMS error after settling). Each is the cheapest configuration equivalent to "
      "the best within the margin (Holm-adjusted one-sided 95 % bounds). Then what changes a "
      "decision. Each line links to its section; docs/results.md gives the rule.");
  std::vector<Document::LinkedLine> lines;
  for (const ScenarioVerdict& s : c.verdicts) {
    for (const auto* v : {&s.nominal, &s.robust}) {
      if (v->ranked.empty()) continue;
      lines.push_back({verdict_line(s, *v, v == &s.robust), s.anchor});
      for (const std::string& finding : findings(*v, s.unit))
        lines.push_back({finding, s.anchor, true});
    }
  }
  // On a controller: the picks of the controller in the loop, by its
  // bound (target_loop_section.hpp); without such runs, the solve-only
  // picks of the problem sets (embedded_section.hpp).
  std::vector<std::string> picks = collect_target_loops(c.results).picks;
  const bool in_loop = !picks.empty();
  if (!in_loop) picks = collect_embedded(c.results).picks;
  for (const std::string& pick : picks) {
    lines.push_back({"on " + pick + (in_loop ? "" : " (the solve alone)"), "embedded"});
  }
  c.doc.linked_list(lines);
}

void write_verdict_tables(Context& c, const ScenarioVerdict& s) {
  if (!s.nominal.ranked.empty()) one_verdict(c, s, s.nominal, false);
  if (!s.robust.ranked.empty()) one_verdict(c, s, s.robust, true);
}

}  // namespace hst::report::detail
