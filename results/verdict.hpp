// The verdict rule (docs/results.md, "The verdict"): how configurations of
// one scenario are compared, written once. Only on the runs they share (the
// same plant and sensor seed), on two criteria: the closed-loop cost (what
// the controllers are asked to minimise) and the RMS tracking error. Each
// configuration that meets the targets is compared with the best of a
// criterion by the paired difference against a declared margin: one-sided
// 95 % bounds, Holm-adjusted over the table, give `equivalent`, `worse` or
// `undetermined`. The recommendation is the cheapest equivalent one, by the
// paired per-run ratio of median solve CPU times. Header-only and dependent
// on nothing of hstbench but the statistics, so the report shares it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "results/statistics.hpp"

namespace hst::verdict {

using stats::Interval;
using stats::Paired;
using stats::Rate;
using stats::RunKey;

enum class Criterion { kClosedLoopCost = 0, kTracking = 1 };
inline constexpr std::array<Criterion, 2> kCriteria{Criterion::kClosedLoopCost,
                                                    Criterion::kTracking};
inline constexpr std::size_t index(Criterion c) { return static_cast<std::size_t>(c); }

// Relative to the best mean of the criterion, or absolute in its unit.
struct Margin {
  double value = 0.05;
  bool relative = true;
  double of(double best) const { return relative ? value * std::abs(best) : value; }
};

struct Rules {
  double target = 0.5;  // the largest acceptable mean RMS error (its upper bound)
  Criterion primary = Criterion::kClosedLoopCost;
  std::array<Margin, 2> margins{};  // per criterion
  double alpha = 0.05;              // one-sided, family-wise over a table
  double as_cheap = 1.10;           // a median-time ratio up to this is as cheap
  // A run set whose comparisons are exact: one plant, no sensor noise.
  bool deterministic = false;
  static constexpr int kMinRuns = 3;  // below it, no statistical claim
};

struct Run {
  double error = std::nan("");  // RMS tracking error after settling
  double cost = std::nan("");   // the closed-loop cost
  bool ok = false;              // status ok: no failure, the reference kept
  int deadline_misses = 0;
  bool chatter = false;
  double suboptimality = std::nan("");  // the run's median over its settled steps
  int below_reference = 0;              // settled steps below J*
  double median_time = std::nan(""), p999_time = std::nan(""), max_time = std::nan("");  // CPU s
  int max_iterations = 0;
  double motor_displacement = std::nan(""), mean_pressure = std::nan("");  // after settling
};

struct Candidate {
  std::string name;
  std::map<RunKey, Run> runs;
  // What the controller optimises (horizon, sampling time, discretisation,
  // cost, model): equal for two solvers of one OCP. Empty: its own.
  std::string formulation{};
};

// How much a run set can say.
enum class Evidence { kNone, kOneRun, kTooFew, kDeterministic, kStatistical };
enum class Class { kBest, kEquivalent, kWorse, kUndetermined, kFailsTargets };

struct Comparison {
  Interval difference;  // this minus the best, paired
  double margin = std::nan("");
  double p_equivalent = 1.0, p_worse = 1.0;  // Holm-adjusted
  Class verdict = Class::kFailsTargets;
  int runs_to_decide = 0;  // undetermined: the runs that would decide; 0: over 1000
};

// A configuration at the optimum of its OCPs: its runs' median
// suboptimality at most this (the open loop's medium profile), none below J*.
inline constexpr double kAtOptimum = 1e-6;

struct Ranked {
  std::string name, formulation;
  std::array<Paired, 2> values;  // per criterion, on the shared runs
  std::array<Interval, 2> mean;  // per criterion
  Paired log_time;               // log of each run's median solve CPU time
  // "Median solve" everywhere: the median over runs of each run's median.
  double median_time = std::nan(""), p999_time = std::nan(""), max_time = std::nan("");
  int max_iterations = 0;
  double suboptimality = std::nan("");  // median of the runs' medians
  int below_reference = 0;
  Rate not_ok;
  int deadline_misses = 0, chattering = 0;
  double motor_displacement = std::nan(""), mean_pressure = std::nan("");  // mean over runs
  bool meets = false;
  std::array<Comparison, 2> versus_best;
  bool at_optimum() const { return below_reference == 0 && std::abs(suboptimality) <= kAtOptimum; }
  bool above_optimum() const { return suboptimality > kAtOptimum; }
};

// One criterion's decision.
struct Choice {
  int best = -1;         // into ranked: the lowest mean of those meeting the targets
  int cheapest = -1;     // of the best and its equivalents, by median solve time
  int recommended = -1;  // of those as cheap as the cheapest, the lowest mean; -1: no claim
  // Some configurations meet the targets, but none has a finite mean on
  // the criterion (runs without a closed-loop cost, or a cost that
  // overflowed): nothing can be ranked, and nothing is recommended.
  bool no_finite_value = false;
  std::vector<int> as_cheap;
};

struct Verdict {
  std::vector<RunKey> shared;  // the runs it is computed on
  std::vector<Ranked> ranked;  // meeting the targets first, then by the primary mean
  // Lacking some of the shared runs: the name and how many of them it has.
  std::vector<std::pair<std::string, int>> unranked;
  Evidence evidence = Evidence::kNone;
  Rules rules;
  std::array<Choice, 2> choice;
  const Choice& of(Criterion c) const { return choice[index(c)]; }
};

// The time of `a` over `b`: exp of the paired mean log ratio of per-run
// medians, with its 95 % interval where there are two runs or more.
inline Interval time_ratio(const Ranked& a, const Ranked& b) {
  Interval i = stats::paired_difference(a.log_time, b.log_time);
  i.mean = std::exp(i.mean), i.low = std::exp(i.low), i.high = std::exp(i.high);
  return i;
}

namespace detail {

inline double mean_of(const std::vector<double>& v) { return stats::mean_interval(v).mean; }

inline Ranked rank_on(const Candidate& c, const std::vector<RunKey>& keys) {
  Ranked r;
  r.name = c.name;
  r.formulation = c.formulation.empty() ? "own:" + c.name : c.formulation;
  std::vector<double> medians, suboptimality, displacement, pressure;
  int not_ok = 0;
  for (const RunKey& key : keys) {
    const Run& run = c.runs.at(key);
    r.values[index(Criterion::kTracking)][key] = run.error;
    r.values[index(Criterion::kClosedLoopCost)][key] = run.cost;
    if (run.median_time > 0.0) r.log_time[key] = std::log(run.median_time);
    medians.push_back(run.median_time);
    r.p999_time = std::fmax(r.p999_time, run.p999_time);
    r.max_time = std::fmax(r.max_time, run.max_time);
    r.max_iterations = std::max(r.max_iterations, run.max_iterations);
    suboptimality.push_back(run.suboptimality);
    r.below_reference += run.below_reference;
    displacement.push_back(run.motor_displacement);
    pressure.push_back(run.mean_pressure);
    not_ok += !run.ok || !std::isfinite(run.error);
    r.deadline_misses += run.deadline_misses;
    r.chattering += run.chatter;
  }
  for (const Criterion k : kCriteria)
    r.mean[index(k)] = stats::mean_interval(stats::values_of(r.values[index(k)]));
  r.median_time = stats::quantile(medians, 0.5);
  r.suboptimality = stats::quantile(suboptimality, 0.5);
  r.motor_displacement = mean_of(displacement);
  r.mean_pressure = mean_of(pressure);
  r.not_ok = stats::clopper_pearson(not_ok, static_cast<int>(keys.size()));
  return r;
}

// Of the run sets the candidates have, the one that gives the most
// comparisons: the candidates holding all of it times its size (the larger
// set on a tie). Five seeds held by eight configurations beat one seed held
// by ten.
inline std::vector<RunKey> shared_keys(const std::vector<Candidate>& candidates) {
  std::vector<RunKey> best;
  std::size_t best_score = 0;
  for (const Candidate& c : candidates) {
    std::size_t holders = 0;
    for (const Candidate& other : candidates) {
      holders += std::all_of(c.runs.begin(), c.runs.end(),
                             [&](const auto& run) { return other.runs.count(run.first) > 0; });
    }
    const std::size_t score = holders * c.runs.size();
    if (score > best_score || (score == best_score && c.runs.size() > best.size())) {
      best_score = score;
      best.clear();
      for (const auto& [key, run] : c.runs) best.push_back(key);
    }
  }
  return best;
}

inline Evidence evidence_of(const std::vector<RunKey>& shared, bool deterministic) {
  std::set<std::string> plants;
  for (const RunKey& key : shared) plants.insert(key.plant);
  if (shared.empty()) return Evidence::kNone;
  if (deterministic && plants.size() == 1) return Evidence::kDeterministic;
  if (shared.size() == 1) return Evidence::kOneRun;
  if (static_cast<int>(shared.size()) < Rules::kMinRuns) return Evidence::kTooFew;
  return Evidence::kStatistical;
}

// The targets, on the upper bound of the mean error where there is evidence
// for one, on the mean otherwise; no run lost, no deadline missed.
inline bool meets(const Ranked& r, const Verdict& v) {
  const Interval& error = r.mean[index(Criterion::kTracking)];
  const double bound =
      v.evidence == Evidence::kStatistical ? error.upper(v.rules.alpha) : error.mean;
  return r.not_ok.k == 0 && r.deadline_misses == 0 && bound <= v.rules.target;
}

inline bool all_finite(const Paired& values) {
  return !values.empty() && std::all_of(values.begin(), values.end(),
                                        [](const auto& v) { return std::isfinite(v.second); });
}

// Every configuration meeting the targets against the criterion's best, of
// those with a finite value on every shared run.
inline void compare(Verdict& v, Criterion c) {
  const std::size_t k = index(c);
  Choice& choice = v.choice[k];
  for (int i = 0; i < static_cast<int>(v.ranked.size()); ++i) {
    const Ranked& r = v.ranked[i];
    if (r.meets && all_finite(r.values[k]) &&
        (choice.best < 0 || r.mean[k].mean < v.ranked[choice.best].mean[k].mean)) {
      choice.best = i;
    }
  }
  if (choice.best < 0) {
    choice.no_finite_value =
        std::any_of(v.ranked.begin(), v.ranked.end(), [](const Ranked& r) { return r.meets; });
    return;
  }
  const Ranked& best = v.ranked[choice.best];
  const double margin = v.rules.margins[k].of(best.mean[k].mean);
  std::vector<Comparison*> family;
  std::vector<double> p_equivalent, p_worse;
  for (Ranked& r : v.ranked) {
    Comparison& x = r.versus_best[k];
    x.margin = margin;
    if (!r.meets) continue;
    if (!all_finite(r.values[k])) {  // a run without the value: no claim either way
      x.verdict = Class::kUndetermined;
      continue;
    }
    x.difference = stats::paired_difference(r.values[k], best.values[k]);
    if (&r == &best) {
      x.verdict = Class::kBest;
    } else if (v.evidence == Evidence::kDeterministic) {
      x.verdict = x.difference.mean <= margin ? Class::kEquivalent : Class::kWorse;
    } else {
      x.verdict = Class::kUndetermined;
      if (v.evidence != Evidence::kStatistical) continue;
      family.push_back(&x);
      p_equivalent.push_back(stats::p_below(x.difference, margin));
      p_worse.push_back(stats::p_above(x.difference, margin));
    }
  }
  const std::vector<double> equivalent = stats::holm(p_equivalent), worse = stats::holm(p_worse);
  for (std::size_t i = 0; i < family.size(); ++i) {
    Comparison& x = *family[i];
    x.p_equivalent = equivalent[i], x.p_worse = worse[i];
    if (x.p_equivalent <= v.rules.alpha) x.verdict = Class::kEquivalent;
    if (x.p_worse <= v.rules.alpha) x.verdict = Class::kWorse;
    if (x.verdict == Class::kUndetermined) {  // Bonferroni's level: what Holm needs at most
      const double alpha = v.rules.alpha / static_cast<double>(family.size());
      x.runs_to_decide = stats::runs_to_decide(x.difference, margin, alpha);
    }
  }
}

// Of the best and its equivalents, the cheapest by mean log median time;
// those whose paired time ratio to it is within rules.as_cheap (its whole
// 95 % interval, where there is one) are as cheap, and the lowest mean of
// them is the recommendation.
inline void choose(Verdict& v, Criterion c) {
  const std::size_t k = index(c);
  Choice& choice = v.choice[k];
  if (choice.best < 0) return;
  if (v.evidence != Evidence::kStatistical && v.evidence != Evidence::kDeterministic) return;
  std::vector<int> pool;
  for (int i = 0; i < static_cast<int>(v.ranked.size()); ++i) {
    const Class verdict = v.ranked[i].versus_best[k].verdict;
    if (verdict == Class::kBest || verdict == Class::kEquivalent) pool.push_back(i);
  }
  std::map<int, double> log_time;  // mean over runs; no time sorts last
  for (int i : pool) {
    const double m = mean_of(stats::values_of(v.ranked[i].log_time));
    log_time[i] = std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
  }
  choice.cheapest = *std::min_element(pool.begin(), pool.end(),
                                      [&](int a, int b) { return log_time[a] < log_time[b]; });
  for (int i : pool) {
    const Interval ratio = time_ratio(v.ranked[i], v.ranked[choice.cheapest]);
    const double bound = ratio.n >= 2 ? ratio.high : ratio.mean;
    if (i == choice.cheapest || bound <= v.rules.as_cheap) choice.as_cheap.push_back(i);
  }
  choice.recommended = *std::min_element(
      choice.as_cheap.begin(), choice.as_cheap.end(),
      [&](int a, int b) { return v.ranked[a].mean[k].mean < v.ranked[b].mean[k].mean; });
}

}  // namespace detail

inline Verdict decide(const std::vector<Candidate>& candidates, const Rules& rules) {
  Verdict v;
  v.rules = rules;
  v.shared = detail::shared_keys(candidates);
  v.evidence = detail::evidence_of(v.shared, rules.deterministic);
  for (const Candidate& c : candidates) {
    const int held = static_cast<int>(std::count_if(
        v.shared.begin(), v.shared.end(), [&](const RunKey& k) { return c.runs.count(k) > 0; }));
    if (held < static_cast<int>(v.shared.size())) {
      v.unranked.emplace_back(c.name, held);
    } else {
      v.ranked.push_back(detail::rank_on(c, v.shared));
    }
  }
  for (Ranked& r : v.ranked) r.meets = detail::meets(r, v);
  const std::size_t primary = index(rules.primary);
  std::stable_sort(v.ranked.begin(), v.ranked.end(), [&](const Ranked& a, const Ranked& b) {
    if (a.meets != b.meets) return a.meets;
    return a.mean[primary].mean < b.mean[primary].mean;
  });
  for (const Criterion c : kCriteria) {
    detail::compare(v, c);
    detail::choose(v, c);
  }
  return v;
}

// Two recommendations that differ: the one by tracking against the one by
// the closed-loop cost, on the shared runs.
struct TradeOff {
  const Ranked *tracking = nullptr, *cost = nullptr;
  Interval error_gain;   // cost's error minus tracking's, paired on the shared runs
  Interval cost_excess;  // tracking's closed-loop cost minus cost's, paired
  double error_margin = std::nan(""), cost_margin = std::nan("");  // the criteria's margins
  double cost_increase = std::nan("");      // tracking's mean cost over cost's, minus 1
  double pressure_increase = std::nan("");  // tracking's mean pressure over cost's, minus 1
};

inline std::optional<TradeOff> trade_off(const Verdict& v) {
  const int by_tracking = v.of(Criterion::kTracking).recommended;
  const int by_cost = v.of(Criterion::kClosedLoopCost).recommended;
  if (by_tracking < 0 || by_cost < 0 || by_tracking == by_cost) return std::nullopt;
  TradeOff t;
  t.tracking = &v.ranked[by_tracking], t.cost = &v.ranked[by_cost];
  constexpr std::size_t kTrack = index(Criterion::kTracking),
                        kCost = index(Criterion::kClosedLoopCost);
  t.error_gain = stats::paired_difference(t.cost->values[kTrack], t.tracking->values[kTrack]);
  t.cost_excess = stats::paired_difference(t.tracking->values[kCost], t.cost->values[kCost]);
  t.error_margin = t.tracking->versus_best[kTrack].margin;
  t.cost_margin = t.cost->versus_best[kCost].margin;
  t.cost_increase = t.tracking->mean[kCost].mean / t.cost->mean[kCost].mean - 1.0;
  t.pressure_increase = t.tracking->mean_pressure / t.cost->mean_pressure - 1.0;
  return t;
}

// A configuration whose solves stay above the optimum of its OCP yet does
// better on a criterion than one of the same OCP at the optimum, by more
// than the margin (the one-sided bound of the paired difference below
// minus the margin; exactly, on a deterministic run set): the formulation,
// not the solver, sets the result.
struct BeatsOptimum {
  std::string above, optimum;  // names
  Criterion criterion = Criterion::kTracking;
  Interval difference;  // above's value minus the optimum's
  double margin = std::nan("");
  Rate above_not_ok, optimum_not_ok;
};

// Per criterion and OCP, against that OCP's best configuration at the optimum.
inline std::vector<BeatsOptimum> beats_optimum(const Verdict& v) {
  std::vector<BeatsOptimum> out;
  if (v.evidence != Evidence::kStatistical && v.evidence != Evidence::kDeterministic) return out;
  for (const Criterion c : kCriteria) {
    const std::size_t k = index(c);
    std::map<std::string, const Ranked*> optimum_of;  // formulation -> its best at the optimum
    for (const Ranked& r : v.ranked) {
      const Ranked*& best = optimum_of[r.formulation];
      if (r.at_optimum() && (!best || r.mean[k].mean < best->mean[k].mean)) best = &r;
    }
    for (const Ranked& r : v.ranked) {
      const Ranked* optimum = optimum_of.at(r.formulation);
      if (!optimum || !r.above_optimum()) continue;
      BeatsOptimum b{r.name,
                     optimum->name,
                     c,
                     stats::paired_difference(r.values[k], optimum->values[k]),
                     v.rules.margins[k].of(optimum->mean[k].mean),
                     r.not_ok,
                     optimum->not_ok};
      const double bound = v.evidence == Evidence::kDeterministic
                               ? b.difference.mean
                               : b.difference.upper(v.rules.alpha);
      if (bound < -b.margin) out.push_back(b);
    }
  }
  return out;
}

}  // namespace hst::verdict
