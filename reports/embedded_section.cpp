#include "reports/embedded_section.hpp"

#include <algorithm>
#include <limits>

namespace hst::report::detail {
namespace {

std::string kib(double bytes) { return fmt(bytes / 1024.0) + " KiB"; }

// The target's pick by the rule of EmbeddedView::picks.
std::string pick(const Json& target) {
  std::string best;
  int solves_of_best = 0;
  double cheapest = std::numeric_limits<double>::infinity();
  for (const Json& c : target["configurations"]) {
    const int solves = c["solves"].get<int>();
    const bool meets = c["passed"].get<int>() == solves && c["converged"].get<int>() == solves &&
                       c["fits"].get<bool>();
    const double worst = c["max_instructions"].get<double>();
    if (meets && worst < cheapest) {
      cheapest = worst;
      best = c["configuration"].get<std::string>();
      solves_of_best = solves;
    }
  }
  const std::string name = target["target"].get<std::string>();
  const std::string rule = "converge on every solve, pass every host check and take at most " +
                           fmt(100 * target["share_of_ts"].get<double>()) + " % of Ts";
  if (best.empty()) return name + ": none of the configurations " + rule;
  const double clock = target["clock_hz"].get<double>();
  return name + ": " + best + ", the cheapest by its worst of " + std::to_string(solves_of_best) +
         " solves (" + fmt(cheapest) + " instructions, at least " + fmt(1e3 * cheapest / clock) +
         " ms at " + fmt(clock / 1e6) + " MHz) of the configurations that " + rule;
}

void add_target(EmbeddedView& view, const Json& t) {
  const std::string name = t["target"].get<std::string>();
  const double clock = t["clock_hz"].get<double>();
  for (const Json& c : t["configurations"]) {
    view.solves.push_back(
        {name, c["configuration"].get<std::string>(), fmt(c["median_instructions"].get<double>()),
         fmt(c["max_instructions"].get<double>()), fmt(c["max_iterations"].get<double>()),
         fmt(1e3 * c["max_instructions"].get<double>() / clock),
         c["fits"].get<bool>() ? "yes" : "no",
         std::to_string(c["passed"].get<int>()) + "/" + std::to_string(c["solves"].get<int>())});
  }
  const Json& m = t["memory"];
  view.memory.push_back(
      {name, t["qemu_machine"].get<std::string>(), t["fpu"].get<std::string>(),
       kib(m["flash_bytes"].get<double>()),
       kib(m["static_ram_bytes"].get<double>() + m["solver_heap_bytes"].get<double>() +
           m["peak_stack_bytes"].get<double>()),
       kib(m["peak_stack_bytes"].get<double>()), fmt(m["sbrk_calls_after_setup"].get<double>())});
  view.picks.push_back(pick(t));
  view.sampling_time_s = t["sampling_time_s"].get<double>();
  view.share_of_ts = t["share_of_ts"].get<double>();
}

}  // namespace

EmbeddedView collect_embedded(const ResultsFolder& results) {
  EmbeddedView view;
  for (const Json& target : results.embedded_targets) add_target(view, target);
  return view;
}

void write_embedded(Context& c, const EmbeddedView& view) {
  if (view.solves.empty()) {
    c.doc.paragraph(
        "No target run in this folder (scripts/embedded.sh: `hstbench embedded RESULTS "
        "--target cortex-m4f|cortex-m7`).");
    return;
  }
  c.doc.paragraph(
      "The harvested problem set solved on the bare-metal targets under QEMU (-icount "
      "shift=0): coordinate_newton is the paper's 10 sweeps, each configuration warm and cold. "
      "Instructions come from SysTick, calibrated by two loops of known length. The time "
      "takes one instruction a cycle at the stated clock: a lower bound, since QEMU counts "
      "instructions, not cycles (no pipeline, cache or flash wait states). It fits when the "
      "worst solve takes at most " +
      fmt(100 * view.share_of_ts) + " % of Ts (" + fmt(1e3 * view.sampling_time_s) +
      " ms). RAM leaves out the harness's own buffers of instances and answers; the solvers' "
      "fixed-size storage is on the stack. Every answer is "
      "checked on the host (docs/embedded.md).");
  c.doc.table({"target", "configuration", "median instructions", "max instructions",
               "max iterations", "max time (ms, lower bound)", "fits", "host checks passed"},
              view.solves);
  c.doc.table({"target", "QEMU machine", "FPU", "flash", "RAM (static, solvers' heap, peak stack)",
               "peak stack", "heap growth after set-up"},
              view.memory);
  c.doc.paragraph("Per target, " + join(view.picks, "; ") + ".");
}

}  // namespace hst::report::detail
