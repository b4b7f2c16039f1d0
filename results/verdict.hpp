// The verdict rule (docs/results.md, "The verdict"): how configurations of
// one scenario are compared, written once. Only on the runs they share (the
// same plant and sensor seed); the mean error with a 95 % Student t interval;
// paired differences against the most accurate configuration; the top group
// (those that cannot be told apart from it at 95 %) and, of it, the cheapest
// (median solve time over the steps, with a distribution-free interval).
// Header-only and dependent on nothing of hstbench, so the report shares it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <compare>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hst::verdict {

// A run's place in a comparison: its plant ("nominal", or what identifies a
// drawn plant) and its sensor-noise seed.
struct RunKey {
  std::string plant;
  unsigned seed = 0;
  auto operator<=>(const RunKey&) const = default;
};

struct Run {
  double error = std::nan("");  // RMS tracking error after settling
  bool ok = false;              // status ok: no failure, the reference kept
  int deadline_misses = 0;
  bool chatter = false;
  double suboptimality = std::nan("");  // the run's median over its settled steps
  std::vector<double> solve_times;      // one per step, seconds
};

struct Candidate {
  std::string name;
  std::map<RunKey, Run> runs;
  // What the controller optimises (horizon, sampling time, discretisation,
  // cost, model): equal for two solvers of one OCP. Empty: its own.
  std::string formulation{};
};

struct Interval {
  double mean = std::nan(""), low = std::nan(""), high = std::nan("");
  int n = 0;
  bool excludes_zero() const { return n >= 2 && (low > 0.0 || high < 0.0); }
  bool overlaps(const Interval& o) const { return !(high < o.low || o.high < low); }
};

// The 97.5 % quantile of Student's t with `dof` degrees of freedom: the table
// to 30, beyond it the Cornish-Fisher expansion (error below 1e-4 there).
inline double t_quantile_975(int dof) {
  static constexpr std::array<double, 30> kTable{
      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::nan("");
  if (dof <= 30) return kTable[static_cast<std::size_t>(dof - 1)];
  const double z = 1.959964, v = dof, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

// The mean of the finite values with its 95 % t interval (none below two).
inline Interval mean_interval(const std::vector<double>& values) {
  Interval out;
  double sum = 0.0;
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v), sum += v;
  }
  out.n = static_cast<int>(finite.size());
  if (out.n == 0) return out;
  out.mean = sum / out.n;
  if (out.n < 2) return out;
  double squares = 0.0;
  for (double v : finite) squares += (v - out.mean) * (v - out.mean);
  const double half = t_quantile_975(out.n - 1) * std::sqrt(squares / (out.n - 1) / out.n);
  out.low = out.mean - half, out.high = out.mean + half;
  return out;
}

// The q-quantile of the samples (the lower empirical one, as schema.hpp) with
// its distribution-free 95 % interval: the order statistics at ranks
// n q -+ 1.96 sqrt(n q (1 - q)). Steps are not independent, so the interval
// says what the sample supports, not what another machine would see.
inline Interval quantile_interval(std::vector<double> samples, double q) {
  Interval out;
  std::erase_if(samples, [](double v) { return !std::isfinite(v); });
  out.n = static_cast<int>(samples.size());
  if (samples.empty()) return out;
  std::sort(samples.begin(), samples.end());
  const double n = static_cast<double>(samples.size());
  const auto at = [&](double rank) {
    return samples[static_cast<std::size_t>(std::clamp(rank, 0.0, n - 1.0))];
  };
  const double half = 1.959964 * std::sqrt(n * q * (1.0 - q));
  out.mean = at(std::floor(q * (n - 1.0)));
  out.low = at(std::floor(n * q - half) - 1.0);
  out.high = at(std::ceil(n * q + half) - 1.0);
  return out;
}

using Errors = std::map<RunKey, double>;

// a's error minus b's, paired on the runs both have.
inline Interval paired_difference(const Errors& a, const Errors& b) {
  std::vector<double> difference;
  for (const auto& [key, error] : a) {
    const auto j = b.find(key);
    if (j != b.end()) difference.push_back(error - j->second);
  }
  return mean_interval(difference);
}

// A configuration at the optimum of its OCPs: its runs' median
// suboptimality at most this (the open loop's medium profile).
inline constexpr double kAtOptimum = 1e-6;

struct Ranked {
  std::string name, formulation;
  Errors errors;  // on the shared runs
  Interval error, median_time, p99_time;
  double suboptimality = std::nan("");  // median of the runs' medians
  int not_ok = 0, deadline_misses = 0, chattering = 0;
  bool meets = false;     // every run ok, no deadline miss, mean error within the target
  bool top = false;       // cannot be told apart from the most accurate at 95 %
  Interval versus_best;   // error minus the most accurate one's, paired
  bool time_tie = false;  // in the top group, median-time interval overlaps the cheapest's
  bool at_optimum() const { return suboptimality <= kAtOptimum; }
};

struct Verdict {
  std::vector<RunKey> shared;  // the runs it is computed on
  std::vector<Ranked> ranked;  // meeting the targets first, then by mean error
  // Lacking some of the shared runs: the name and how many of them it has.
  std::vector<std::pair<std::string, int>> unranked;
  int recommended = -1;  // into ranked; -1 when none meets the targets
};

namespace detail {

inline Ranked rank_on(const Candidate& c, const std::vector<RunKey>& keys, double target) {
  Ranked r;
  r.name = c.name;
  r.formulation = c.formulation.empty() ? "own:" + c.name : c.formulation;
  std::vector<double> errors, suboptimality, times;
  for (const RunKey& key : keys) {
    const Run& run = c.runs.at(key);
    errors.push_back(run.error);
    r.errors[key] = run.error;
    suboptimality.push_back(run.suboptimality);
    times.insert(times.end(), run.solve_times.begin(), run.solve_times.end());
    r.not_ok += !run.ok || !std::isfinite(run.error);
    r.deadline_misses += run.deadline_misses;
    r.chattering += run.chatter;
  }
  r.error = mean_interval(errors);
  r.median_time = quantile_interval(times, 0.5);
  r.p99_time = quantile_interval(times, 0.99);
  r.suboptimality = quantile_interval(suboptimality, 0.5).mean;
  r.meets = r.not_ok == 0 && r.deadline_misses == 0 && r.error.mean <= target;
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

}  // namespace detail

// `target`: the largest mean error that meets the accuracy target.
inline Verdict decide(const std::vector<Candidate>& candidates, double target) {
  Verdict v;
  v.shared = detail::shared_keys(candidates);
  for (const Candidate& c : candidates) {
    const int held = static_cast<int>(std::count_if(
        v.shared.begin(), v.shared.end(), [&](const RunKey& k) { return c.runs.count(k) > 0; }));
    if (held < static_cast<int>(v.shared.size())) {
      v.unranked.emplace_back(c.name, held);
    } else {
      v.ranked.push_back(detail::rank_on(c, v.shared, target));
    }
  }
  std::stable_sort(v.ranked.begin(), v.ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.meets != b.meets) return a.meets;
    return a.error.mean < b.error.mean;
  });
  if (v.ranked.empty() || !v.ranked.front().meets) return v;
  const Ranked& best = v.ranked.front();
  for (Ranked& r : v.ranked) {
    if (!r.meets) break;
    r.versus_best = paired_difference(r.errors, best.errors);
    r.top = !r.versus_best.excludes_zero();
  }
  // The cheapest of the top group by median solve time; those whose interval
  // overlaps it are as cheap within noise, and the most accurate of them is
  // the recommendation.
  int cheapest = 0;
  for (int i = 0; i < static_cast<int>(v.ranked.size()); ++i) {
    if (v.ranked[i].top && v.ranked[i].median_time.mean < v.ranked[cheapest].median_time.mean) {
      cheapest = i;
    }
  }
  for (Ranked& r : v.ranked) {
    r.time_tie = r.top && r.median_time.overlaps(v.ranked[cheapest].median_time);
  }
  for (int i = 0; i < static_cast<int>(v.ranked.size()); ++i) {
    if (v.ranked[i].time_tie) {  // ranked is sorted by error: the first is the most accurate
      v.recommended = i;
      break;
    }
  }
  return v;
}

// A configuration whose solves stay above the optimum yet tracks better than
// one at the optimum on the same runs (the paired interval below zero), or
// loses fewer of them: the formulation, not the solver, sets the result.
struct BeatsOptimum {
  std::string above, optimum;  // names
  Interval difference;         // above's error minus the optimum's
  int above_not_ok = 0, optimum_not_ok = 0;
  bool tracks_better = false, keeps_more = false;
};

// The most accurate configuration at the optimum (nullptr when none is), or
// above it.
inline const Ranked* most_accurate(const Verdict& v, bool at_optimum) {
  const Ranked* best = nullptr;
  for (const Ranked& r : v.ranked) {
    const bool here = at_optimum ? r.at_optimum() : r.suboptimality > kAtOptimum;
    if (here && (!best || r.error.mean < best->error.mean)) best = &r;
  }
  return best;
}

inline std::vector<BeatsOptimum> beats_optimum(const Verdict& v) {
  std::vector<BeatsOptimum> out;
  const Ranked* optimum = most_accurate(v, true);
  if (!optimum) return out;
  for (const Ranked& r : v.ranked) {
    if (!(r.suboptimality > kAtOptimum)) continue;
    BeatsOptimum b{r.name, optimum->name, paired_difference(r.errors, optimum->errors)};
    b.tracks_better = b.difference.excludes_zero() && b.difference.high < 0.0;
    b.above_not_ok = r.not_ok, b.optimum_not_ok = optimum->not_ok;
    b.keeps_more = r.not_ok < optimum->not_ok;
    if (b.tracks_better || b.keeps_more) out.push_back(b);
  }
  return out;
}

// Several formulations solved to the optimum (configs/formulation.yaml):
// which tracks best, which chatter least and lose fewest runs, and the best
// of them against the most accurate configuration above the optimum.
struct Formulations {
  int count = 0;                     // configurations at the optimum
  int formulations = 0;              // distinct formulations among them
  std::optional<Ranked> best;        // the most accurate of them
  std::optional<Ranked> above;       // the most accurate above the optimum, if any
  Interval above_minus_best;         // paired, on the shared runs
  std::vector<std::string> calmest;  // fewest chattering runs (all tied)
  std::vector<std::string> safest;   // fewest runs not ok (all tied)
  int fewest_chattering = 0, fewest_not_ok = 0;
};

inline Formulations formulations(const Verdict& v) {
  Formulations f;
  if (const Ranked* best = most_accurate(v, true)) f.best = *best;
  if (const Ranked* above = most_accurate(v, false)) f.above = *above;
  if (f.best && f.above) f.above_minus_best = paired_difference(f.above->errors, f.best->errors);
  f.fewest_chattering = f.fewest_not_ok = std::numeric_limits<int>::max();
  std::set<std::string> distinct;
  for (const Ranked& r : v.ranked) {
    if (!r.at_optimum()) continue;
    ++f.count;
    distinct.insert(r.formulation);
    f.fewest_chattering = std::min(f.fewest_chattering, r.chattering);
    f.fewest_not_ok = std::min(f.fewest_not_ok, r.not_ok);
  }
  f.formulations = static_cast<int>(distinct.size());
  for (const Ranked& r : v.ranked) {
    if (!r.at_optimum()) continue;
    if (r.chattering == f.fewest_chattering) f.calmest.push_back(r.name);
    if (r.not_ok == f.fewest_not_ok) f.safest.push_back(r.name);
  }
  return f;
}

}  // namespace hst::verdict
