#include "results/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "results/record_checks.hpp"
#include "results/record_json.hpp"
#include "results/records.hpp"
#include "results/schema.hpp"
#include "results/statistics.hpp"

namespace hst {
namespace {

using Json = nlohmann::ordered_json;
using Statistic = std::function<double(const std::vector<double>&)>;

struct Run {
  std::string draw;  // "draw=3", or "" outside a draw experiment
  unsigned seed = 0;
  stats::RunKey key;          // pairs runs as the verdict does: the plant's values and the seed
  double rms = std::nan("");  // after settling
  bool ok = false, missed_deadline = false;
  std::map<std::string, double> ratios;  // plant / model, per parameter
};

double number(const Json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? std::nan("") : sum / static_cast<double>(v.size());
}

using stats::quantile;

// The percentile bootstrap's 95 % interval of `statistic` over `values`.
std::pair<double, double> bootstrap(const std::vector<double>& values, const Statistic& statistic,
                                    std::mt19937& rng) {
  if (values.size() < 2) return {std::nan(""), std::nan("")};
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  std::vector<double> estimates(kBootstrapResamples), resample(values.size());
  for (double& estimate : estimates) {
    for (double& x : resample) x = values[pick(rng)];
    estimate = statistic(resample);
  }
  std::sort(estimates.begin(), estimates.end());
  return {stats::quantile_of_sorted(estimates, 0.025), stats::quantile_of_sorted(estimates, 0.975)};
}

// Average ranks (ties share theirs), then Pearson on them: Spearman's rho.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mx = mean(rx), my = mean(ry);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  return sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : std::nan("");
}

// An estimate and its interval, as the rows hold them.
struct Estimate {
  double value, low, high;
};
Estimate of_rate(const stats::Rate& rate) { return {rate.value(), rate.low, rate.high}; }
Estimate with_bootstrap(double value, std::pair<double, double> ci) {
  return {value, ci.first, ci.second};
}

Run read_run(const Json& record, const std::string& draw) {
  using schema::at;
  Run run;
  run.draw = draw;
  const double seed = number(at(at(record, schema::key::kDefinition), "seed"));
  // A seed out of range (a damaged record) is read as 0: the cast would be undefined.
  run.seed = seed >= 0.0 && seed <= 4294967295.0 ? static_cast<unsigned>(seed) : 0u;
  run.ok = at(record, schema::key::kStatus) == schema::status::kOk;
  std::vector<std::string> unread;  // a summary's problems are the report's to name
  const Json& written = at(record, schema::key::kSummary);
  const auto summary = hst::record::from_json<hst::record::ClosedLoopSummary>(written, unread);
  run.rms = summary.rms_error_settled;
  run.missed_deadline = summary.deadline_misses > 0;
  const Json& resolved = at(record, schema::key::kResolved);
  const Json& plant = at(resolved, schema::resolved::kPlantParameterValues);
  run.key = {plant.dump(), run.seed};
  const Json& model = at(resolved, schema::resolved::kModelParameterValues);
  if (plant.is_object() && model.is_object()) {
    for (const auto& [key, value] : plant.items()) {
      const double p = number(value), m = number(at(model, key.c_str()));
      if (std::isfinite(p) && std::isfinite(m) && m != 0.0) run.ratios[key] = p / m;
    }
  }
  return run;
}

using Where = std::pair<std::string, std::string>;  // (experiment, scenario)
using Configurations = std::map<std::string, std::vector<Run>>;

// (experiment, scenario) -> configuration (the variant without its draw) -> runs
std::map<Where, Configurations> group_runs(const std::vector<Json>& records) {
  using schema::at;
  std::map<Where, Configurations> groups;
  for (const Json& record : records) {
    const Json& d = at(record, schema::key::kDefinition);
    const Json& variant = at(d, "variant");
    const auto [rest, draw] =
        schema::split_draw(variant.is_string() ? variant.get<std::string>() : "");
    const Json& controller = at(at(d, "controller"), "name");
    const Json& scenario = at(at(d, "scenario"), "name");
    const Json& experiment = at(d, "experiment");
    if (!controller.is_string() || !scenario.is_string() || !experiment.is_string()) continue;
    const std::string configuration =
        controller.get<std::string>() + (rest.empty() ? "" : " [" + rest + "]");
    groups[{experiment.get<std::string>(), scenario.get<std::string>()}][configuration].push_back(
        read_run(record, draw));
  }
  return groups;
}

// A configuration's error statistics with bootstrap intervals, and its
// failure and deadline-miss rates with Clopper-Pearson intervals.
record::RobustnessRow summary_row(const Where& where, const std::string& configuration,
                                  const std::vector<Run>& runs, std::mt19937& rng) {
  const Statistic mean_of = [](const std::vector<double>& v) { return mean(v); };
  const Statistic median_of = [](const std::vector<double>& v) { return quantile(v, 0.5); };
  const Statistic p95_of = [](const std::vector<double>& v) { return quantile(v, 0.95); };
  std::vector<double> rms;
  int failed = 0, missed = 0;
  std::set<std::string> draws;
  std::set<unsigned> seeds;
  for (const Run& r : runs) {
    if (std::isfinite(r.rms)) rms.push_back(r.rms);
    failed += !r.ok;
    missed += r.missed_deadline;
    draws.insert(r.draw);
    seeds.insert(r.seed);
  }
  const int n = static_cast<int>(runs.size());
  const Estimate mean_rms = with_bootstrap(mean(rms), bootstrap(rms, mean_of, rng));
  const Estimate median_rms = with_bootstrap(quantile(rms, 0.5), bootstrap(rms, median_of, rng));
  const Estimate p95_rms = with_bootstrap(quantile(rms, 0.95), bootstrap(rms, p95_of, rng));
  const Estimate failures = of_rate(stats::clopper_pearson(failed, n));
  const Estimate misses = of_rate(stats::clopper_pearson(missed, n));
  return {.experiment = where.first,
          .scenario = where.second,
          .configuration = configuration,
          .runs = n,
          .draws = draws.count("") ? 0 : static_cast<int>(draws.size()),
          .seeds = static_cast<int>(seeds.size()),
          .rms_settled_mean = mean_rms.value,
          .rms_settled_mean_ci_low = mean_rms.low,
          .rms_settled_mean_ci_high = mean_rms.high,
          .rms_settled_median = median_rms.value,
          .rms_settled_median_ci_low = median_rms.low,
          .rms_settled_median_ci_high = median_rms.high,
          .rms_settled_p95 = p95_rms.value,
          .rms_settled_p95_ci_low = p95_rms.low,
          .rms_settled_p95_ci_high = p95_rms.high,
          .rms_settled_worst = quantile(rms, 1.0),
          .failure_rate = failures.value,
          .failure_rate_ci_low = failures.low,
          .failure_rate_ci_high = failures.high,
          .deadline_miss_rate = misses.value,
          .deadline_miss_rate_ci_low = misses.low,
          .deadline_miss_rate_ci_high = misses.high};
}

// Sensitivity: rank correlation of the error with each parameter that varies.
void add_sensitivity(const Where& where, const std::string& configuration,
                     const std::vector<Run>& runs,
                     std::vector<record::RobustnessSensitivity>& out) {
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> by_parameter;
  for (const Run& r : runs) {
    if (!std::isfinite(r.rms)) continue;
    for (const auto& [key, ratio] : r.ratios) {
      by_parameter[key].first.push_back(ratio);
      by_parameter[key].second.push_back(r.rms);
    }
  }
  for (const auto& [key, xy] : by_parameter) {
    const double rho = spearman(xy.first, xy.second);
    if (!std::isfinite(rho)) continue;  // the parameter did not vary
    out.push_back({.experiment = where.first,
                   .scenario = where.second,
                   .configuration = configuration,
                   .parameter = key,
                   .runs = static_cast<int>(xy.first.size()),
                   .spearman_rho = rho});
  }
}

// Paired comparisons: the same draw and seed under two configurations.
void add_pairs(const Where& where, const Configurations& configurations,
               std::vector<record::RobustnessPair>& out) {
  for (auto a = configurations.begin(); a != configurations.end(); ++a) {
    for (auto b = std::next(a); b != configurations.end(); ++b) {
      stats::Paired of_a, of_b;
      for (const Run& r : a->second) of_a.emplace(r.key, r.rms);
      for (const Run& r : b->second) of_b.emplace(r.key, r.rms);
      const std::vector<double> difference = stats::paired_differences(of_a, of_b);
      const auto a_better =
          std::count_if(difference.begin(), difference.end(), [](double d) { return d < 0.0; });
      if (difference.size() < 2) continue;
      // The verdict's rule (verdict.hpp): a paired t interval, told apart
      // at 95 % when it excludes 0.
      const stats::Interval ci = stats::mean_interval(difference);
      out.push_back({.experiment = where.first,
                     .scenario = where.second,
                     .configuration_a = a->first,
                     .configuration_b = b->first,
                     .pairs = static_cast<int>(difference.size()),
                     .a_better_fraction =
                         static_cast<double>(a_better) / static_cast<double>(difference.size()),
                     .mean_difference = ci.mean,
                     .mean_difference_ci_low = ci.low,
                     .mean_difference_ci_high = ci.high,
                     .distinguishable = ci.excludes_zero()});
    }
  }
}

}  // namespace

record::Robustness robustness_tables(const std::vector<Json>& records) {
  record::Robustness out;
  std::mt19937 rng(kBootstrapSeed);
  for (const auto& [where, configurations] : group_runs(records)) {
    for (const auto& [configuration, runs] : configurations) {
      if (runs.size() < 2) continue;
      out.summary.push_back(summary_row(where, configuration, runs, rng));
      add_sensitivity(where, configuration, runs, out.sensitivity);
    }
    add_pairs(where, configurations, out.pairs);
  }
  return out;
}

}  // namespace hst
