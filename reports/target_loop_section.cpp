#include "reports/target_loop_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>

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

const ClosedLoopRecord* host_twin(const ResultsFolder& results, const ClosedLoopRecord& run) {
  const Json wanted = what_runs(run);
  for (const ClosedLoopRecord& other : results.runs) {
    if (other.has_summary && target_of(other).empty() && other.scenario == run.scenario &&
        other.seed == run.seed && other.variant == run.variant && what_runs(other) == wanted) {
      return &other;
    }
  }
  return nullptr;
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
};

std::vector<std::string> step_row(const std::string& key, const Configuration& c, double share) {
  std::vector<double> medians, shares;
  double p999 = 0, max = 0, bound = 0, bound_share = 0, capped = 0, clock = 0, flash = 0, ram = 0;
  for (const ClosedLoopRecord* run : c.runs) {
    const record::TargetSteps& t = run->summary.target;
    medians.push_back(t.step_instructions_median);
    shares.push_back(t.solve_share_median);
    p999 = std::max(p999, t.step_instructions_p999);
    max = std::max(max, t.step_instructions_max);
    bound = std::max(bound, t.bound_instructions);
    bound_share = std::max(bound_share, t.bound_share_of_ts);
    capped += t.capped_steps;
    clock = t.clock_hz;
    flash = std::max(flash, t.flash_bytes);
    ram = std::max(ram, t.ram_bytes);
  }
  std::sort(medians.begin(), medians.end());
  std::sort(shares.begin(), shares.end());
  const std::size_t middle = medians.size() / 2;
  return {key,
          std::to_string(c.runs.size()),
          fmt(medians[middle]),
          fmt(p999),
          fmt(max),
          percent(shares[middle]),
          fmt(bound),
          fmt(1e3 * bound / clock) + " at " + fmt(clock / 1e6) + " MHz",
          percent(bound_share),
          bound_share <= share ? "yes" : "no",
          fmt(capped),
          kib(flash),
          kib(ram),
          kib(kPartRam - ram)};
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
  }
  TargetLoopView view;
  for (const auto& [key, c] : configurations) {
    view.steps.push_back(step_row(key, c, view.share_of_ts));
    const Agreement& a = c.agreement;
    if (a.compared == 0) continue;
    view.agreement.push_back({key, std::to_string(a.compared), fmt(a.cost_difference),
                              fmt(a.tracking_difference), fmt(a.input_difference),
                              std::to_string(a.status_differences)});
  }
  return view;
}

void write_target_loops(Context& c, const TargetLoopView& view) {
  if (view.steps.empty()) return;
  c.doc.paragraph(
      "Processor in the loop: the whole controller (UKF, the problem updated in place, the "
      "solve, the shift) on the target under QEMU, the plant on the host. A step's worst case "
      "is bounded by its largest fixed part (all but its solve's iterations) plus the iteration "
      "cap times the longest iteration measured in the run; it fits when that bound's time at "
      "the stated clock, one instruction a cycle, is at most " +
      fmt(100 * view.share_of_ts) +
      " % of Ts. Capped steps are the solves the cap or the deadline stopped; such a step "
      "applies its best feasible input. Each configuration has its own firmware, as a "
      "deployed controller would: flash is its text and data, RAM its static data, the "
      "kernel's storage (allocated at the set-up, the heap locked after it) and the peak "
      "stack.");
  c.doc.table(
      {"target, configuration", "runs", "step median", "step p99.9", "step max",
       "solve's share (median)", "bound (instructions)", "bound (ms)", "bound's share of Ts",
       "fits by the bound", "capped steps", "flash", "RAM", "of 128 KiB RAM, left"},
      view.steps);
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
