#include "reports/target_loop_section.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>

#include "results/worst_case_bound.hpp"

namespace hst::report::detail {
namespace {

// A closed-loop run's controller with what it is, not where it runs: the
// definition without its name and target.
Json what_runs(const ClosedLoopRecord& run) {
  Json controller = run.record.at("definition").at("controller");
  controller.erase("name");
  controller.erase("target");
  return controller;
}

std::string target_of(const ClosedLoopRecord& run) {
  const Json& controller = run.record.at("definition").at("controller");
  return controller.contains("target") ? json_text(controller.at("target")) : "";
}

// The run of the same scenario, seed and variant, with a summary, that
// `matches` accepts; nullptr if none.
template <typename Matches>
const ClosedLoopRecord* twin_of(const ResultsFolder& results, const ClosedLoopRecord& run,
                                Matches matches) {
  for (const ClosedLoopRecord& other : results.runs) {
    if (other.has_summary && other.scenario == run.scenario && other.seed == run.seed &&
        other.variant == run.variant && matches(other)) {
      return &other;
    }
  }
  return nullptr;
}

const ClosedLoopRecord* host_twin(const ResultsFolder& results, const ClosedLoopRecord& run) {
  const Json wanted = what_runs(run);
  return twin_of(results, run, [&](const ClosedLoopRecord& other) {
    return target_of(other).empty() && what_runs(other) == wanted;
  });
}

// The controller with its iteration cap taken out, for the uncapped twin.
Json without_cap(const ClosedLoopRecord& run) {
  Json controller = what_runs(run);
  if (controller.contains("options")) {
    controller["options"].erase("max_iterations");
    if (controller["options"].empty()) controller.erase("options");
  }
  return controller;
}

bool is_capped(const ClosedLoopRecord& run) { return without_cap(run) != what_runs(run); }

// The same controller on the same target, scenario and seed, uncapped.
const ClosedLoopRecord* uncapped_twin(const ResultsFolder& results, const ClosedLoopRecord& run) {
  if (!is_capped(run)) return nullptr;
  const Json wanted = without_cap(run);
  return twin_of(results, run, [&](const ClosedLoopRecord& other) {
    return target_of(other) == target_of(run) && !is_capped(other) && what_runs(other) == wanted;
  });
}

constexpr double kPartRam = 128 * 1024.0;  // a small part's RAM, bytes

std::string kib(double bytes) { return fmt(bytes / 1024.0) + " KiB"; }

struct Agreement {
  double cost_difference = 0, tracking_difference = 0, input_difference = 0;
  int status_differences = 0, compared = 0;
};

void add_agreement(Agreement& a, const ClosedLoopRecord& target, const ClosedLoopRecord& host) {
  const record::ClosedLoopSummary& t = target.summary;
  const record::ClosedLoopSummary& h = host.summary;
  a.cost_difference =
      std::max(a.cost_difference, std::abs(t.closed_loop_cost / h.closed_loop_cost - 1));
  a.tracking_difference =
      std::max(a.tracking_difference, std::abs(t.rms_error_settled - h.rms_error_settled));
  for (const char* input : {"u_M", "u_P"}) {
    const std::vector<double> x = target.trajectory.numbers(input),
                              y = host.trajectory.numbers(input);
    for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) {
      a.input_difference = std::max(a.input_difference, std::abs(x[k] - y[k]));
    }
  }
  const std::vector<std::string> x = target.trajectory.texts("solve_status"),
                                 y = host.trajectory.texts("solve_status");
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k)
    a.status_differences += x[k] != y[k];
  ++a.compared;
}

struct Configuration {
  std::vector<const ClosedLoopRecord*> runs;
  Agreement agreement;
  // The closed-loop cost's relative difference from the uncapped runs, the
  // largest in magnitude; NaN for an uncapped configuration or without twins.
  double cost_against_uncapped = std::nan("");
};

void add_cap_effect(Configuration& c, const ClosedLoopRecord& run, const ClosedLoopRecord& twin) {
  const double d = run.summary.closed_loop_cost / twin.summary.closed_loop_cost - 1;
  if (!(std::abs(d) <= std::abs(c.cost_against_uncapped))) c.cost_against_uncapped = d;
}

// The largest of a figure over a configuration's runs.
template <typename Field>
double largest(const Configuration& c, Field field) {
  double m = 0;
  for (const ClosedLoopRecord* run : c.runs) m = std::max(m, field(run->summary.target));
  return m;
}

double median_of(const Configuration& c, double record::TargetSteps::*field) {
  std::vector<double> values;
  for (const ClosedLoopRecord* run : c.runs) values.push_back(run->summary.target.*field);
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

std::vector<std::string> step_row(const std::string& key, const Configuration& c) {
  using T = record::TargetSteps;
  const double ram = largest(c, [](const T& t) { return t.ram_bytes; });
  double capped = 0;
  for (const ClosedLoopRecord* run : c.runs) capped += run->summary.target.capped_steps;
  return {key,
          std::to_string(c.runs.size()),
          fmt(median_of(c, &T::step_instructions_median)),
          fmt(largest(c, [](const T& t) { return t.step_instructions_p999; })),
          fmt(largest(c, [](const T& t) { return t.step_instructions_max; })),
          percent(median_of(c, &T::solve_share_median)),
          fmt(capped),
          fmt(c.cost_against_uncapped),
          kib(largest(c, [](const T& t) { return t.flash_bytes; })),
          kib(ram),
          kib(kPartRam - ram)};
}

// A configuration's bound: the largest over its runs, each in the cycles
// an instruction of the configuration's mix (measured by one of its runs).
// NaN where no run measured it: then it cannot fit.
struct Bound {
  double instructions = 0, cycles = 0, pessimistic = 0, share = 0, clock = 0;
  double cpi[4] = {0, 0, 0, 0};  // fixed, iterations; nominal, pessimistic
  bool fits(double share_of_ts) const { return share <= share_of_ts; }
};

Bound bound_of(const Configuration& c) {
  Bound b;
  std::fill(std::begin(b.cpi), std::end(b.cpi), std::nan(""));
  for (const ClosedLoopRecord* run : c.runs) {
    const record::TargetSteps& t = run->summary.target;
    if (!(t.mix_steps > 0)) continue;
    const double measured[4] = {t.cpi_fixed, t.cpi_iterations, t.cpi_fixed_pessimistic,
                                t.cpi_iterations_pessimistic};
    for (int i = 0; i < 4; ++i)
      b.cpi[i] = std::isnan(b.cpi[i]) ? measured[i] : std::max(b.cpi[i], measured[i]);
  }
  for (const ClosedLoopRecord* run : c.runs) {
    const record::TargetSteps& t = run->summary.target;
    const int cap = static_cast<int>(t.iteration_cap);
    const auto cycles = [&](double fixed, double iterations) {
      return worst_case_bound(t.fixed_instructions_max * fixed, cap,
                              t.longest_iteration_instructions * iterations);
    };
    b.instructions = std::max(b.instructions, t.bound_instructions);
    b.cycles = std::max(b.cycles, cycles(b.cpi[0], b.cpi[1]));
    b.pessimistic = std::max(b.pessimistic, cycles(b.cpi[2], b.cpi[3]));
    b.share = std::max(b.share, b.pessimistic / t.clock_hz / t.sampling_time_s);
    b.clock = t.clock_hz;
  }
  if (std::isnan(b.cpi[0])) b.cycles = b.pessimistic = b.share = std::nan("");
  return b;
}

std::vector<std::string> bound_row(const std::string& key, const Bound& b, double share) {
  const std::string mhz = fmt(b.clock / 1e6) + " MHz";
  return {key,
          fmt(b.instructions),
          fmt(b.cpi[0]) + " / " + fmt(b.cpi[1]),
          fmt(b.cpi[2]) + " / " + fmt(b.cpi[3]),
          fmt(b.cycles) + " - " + fmt(b.pessimistic),
          fmt(1e3 * b.cycles / b.clock) + " - " + fmt(1e3 * b.pessimistic / b.clock) + " at " + mhz,
          percent(b.share),
          b.fits(share) ? "yes" : "no"};
}

// Per target, the configuration with the smallest pessimistic bound among
// those whose runs all ended ok and that fit by it.
std::vector<std::string> picks_of(const std::map<std::string, Configuration>& configurations,
                                  const std::map<std::string, Bound>& bounds, double share) {
  std::map<std::string, std::pair<std::string, Bound>> best;  // by target
  std::set<std::string> targets;
  for (const auto& [key, c] : configurations) {
    const std::string target = target_of(*c.runs.front());
    targets.insert(target);
    const Bound& b = bounds.at(key);
    const bool ok = std::all_of(c.runs.begin(), c.runs.end(),
                                [](const ClosedLoopRecord* r) { return r->status == "ok"; });
    if (!ok || !b.fits(share)) continue;
    const auto found = best.find(target);
    if (found == best.end() || b.pessimistic < found->second.second.pessimistic)
      best[target] = {c.runs.front()->label(), b};
  }
  std::vector<std::string> picks;
  for (const std::string& target : targets) {
    const auto found = best.find(target);
    if (found == best.end()) {
      picks.push_back(target + ": no configuration in the loop fits " + fmt(100 * share) +
                      " % of Ts by its pessimistic bound");
      continue;
    }
    const Bound& b = found->second.second;
    picks.push_back(target + ": " + found->second.first + " in the loop, bounded at " +
                    fmt(1e3 * b.pessimistic / b.clock) + " ms at " + fmt(b.clock / 1e6) +
                    " MHz, pessimistic (" + percent(b.share) + " of Ts)");
  }
  return picks;
}

}  // namespace

TargetLoopView collect_target_loops(const ResultsFolder& results) {
  std::map<std::string, Configuration> configurations;  // "target, configuration"
  for (const ClosedLoopRecord& run : results.runs) {
    if (!run.has_summary || !std::isfinite(run.summary.target.clock_hz)) continue;
    Configuration& c = configurations[target_of(run) + ", " + run.label()];
    c.runs.push_back(&run);
    if (const ClosedLoopRecord* host = host_twin(results, run))
      add_agreement(c.agreement, run, *host);
    if (const ClosedLoopRecord* uncapped = uncapped_twin(results, run))
      add_cap_effect(c, run, *uncapped);
  }
  TargetLoopView view;
  std::map<std::string, Bound> bounds;
  for (const auto& [key, c] : configurations) {
    view.steps.push_back(step_row(key, c));
    bounds[key] = bound_of(c);
    view.bounds.push_back(bound_row(key, bounds[key], view.share_of_ts));
    const Agreement& a = c.agreement;
    if (a.compared == 0) continue;
    view.agreement.push_back({key, std::to_string(a.compared), fmt(a.cost_difference),
                              fmt(a.tracking_difference), fmt(a.input_difference),
                              std::to_string(a.status_differences)});
  }
  view.picks = picks_of(configurations, bounds, view.share_of_ts);
  return view;
}

void write_target_loops(Context& c, const TargetLoopView& view) {
  if (view.steps.empty()) return;
  c.doc.paragraph(
      "Processor in the loop: the whole controller (UKF, the problem updated in place, the "
      "solve, the shift) on the target under QEMU, the plant on the host. Capped steps are the "
      "solves the cap or the deadline stopped; such a step applies its best feasible input, "
      "and what that costs is the closed-loop cost's relative difference from the same "
      "controller's uncapped run on the target (the largest in magnitude). "
      "Each configuration has its own firmware, as a deployed controller would: flash is its "
      "text and data, RAM its static data, the kernel's storage (allocated at the set-up, the "
      "heap locked after it) and the peak stack.");
  c.doc.table({"target, configuration", "runs", "step median", "step p99.9", "step max",
               "solve's share (median)", "capped steps", "closed-loop cost vs uncapped", "flash",
               "RAM", "of 128 KiB RAM, left"},
              view.steps);
  c.doc.paragraph(
      "A step's worst case is bounded by its largest fixed part (all but its solve's "
      "iterations) plus the iteration cap times the longest iteration measured in the run. In "
      "cycles, each part takes the cycles an instruction of its own executed mix, from the "
      "run's first steps replayed under QEMU's exec log (docs/embedded.md, \"Cycles\"): "
      "nominal with flash hidden by the prefetch buffer or cache, pessimistic with the part's "
      "wait states on every taken branch and literal load. These are estimates, not "
      "measurements. A configuration fits when its pessimistic bound is at most " +
      fmt(100 * view.share_of_ts) + " % of Ts.");
  c.doc.table(
      {"target, configuration", "bound (instructions)", "cycles an instruction, fixed / iterations",
       "the same, pessimistic", "bound (cycles), nominal - pessimistic", "bound (ms)",
       "pessimistic share of Ts", "fits by the bound"},
      view.bounds);
  c.doc.paragraph("In the loop, per target, " + join(view.picks, "; ") + ".");
  if (view.agreement.empty()) return;
  c.doc.paragraph(
      "Each target run beside the host's run of the same configuration, scenario and seed "
      "(largest over the runs compared): the closed-loop cost's relative difference, the "
      "settled RMS tracking error's difference, the largest difference of an applied input, "
      "and the steps whose solve statuses differ.");
  c.doc.table({"target, configuration", "runs compared", "closed-loop cost (relative)",
               "tracking (RMS, settled)", "largest input difference", "status differences"},
              view.agreement);
}

}  // namespace hst::report::detail
