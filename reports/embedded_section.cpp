#include "reports/embedded_section.hpp"

#include <algorithm>
#include <limits>

namespace hst::report::detail {
namespace {

std::string kib(double bytes) { return fmt(bytes / 1024.0) + " KiB"; }

// The target's pick by the rule of EmbeddedView::picks.
std::string pick(const Json& target) {
  std::string best;
  double cheapest = std::numeric_limits<double>::infinity();
  for (const Json& c : target["configurations"]) {
    const int solves = c["solves"].get<int>();
    const bool meets = c["passed"].get<int>() == solves && c["converged"].get<int>() == solves &&
                       c["fits"].get<bool>();
    const double worst = c["max_instructions"].get<double>();
    if (meets && worst < cheapest) {
      cheapest = worst;
      best = c["configuration"].get<std::string>();
    }
  }
  const std::string name = target["target"].get<std::string>();
  if (best.empty()) return name + ": no configuration meets the rule";
  return name + ": " + best + " (" + fmt(cheapest) + " instructions at worst, " +
         fmt(1e3 * cheapest / target["clock_hz"].get<double>()) + " ms at " +
         fmt(target["clock_hz"].get<double>() / 1e6) + " MHz)";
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
  c.doc.paragraph(
      "The cheapest configuration that converges on every instance, passes every host check "
      "and fits: " +
      join(view.picks, "; ") + ".");
}

}  // namespace hst::report::detail
