#include "reports/embedded_section.hpp"

#include <algorithm>
#include <limits>

namespace hst::report::detail {
namespace {

std::string kib(double bytes) { return fmt(bytes / 1024.0) + " KiB"; }

// The target's pick by the rule of EmbeddedView::picks.
std::string pick(const record::EmbeddedTarget& target) {
  const record::EmbeddedConfiguration* best = nullptr;
  for (const record::EmbeddedConfiguration& c : target.configurations) {
    const bool meets = c.passed == c.solves && c.converged == c.solves && c.fits;
    if (meets && (best == nullptr || c.max_instructions < best->max_instructions)) best = &c;
  }
  const std::string rule = "converge on every solve, pass every host check and take at most " +
                           fmt(100 * target.share_of_ts) + " % of their Ts";
  if (best == nullptr) return target.target + ": none of the configurations " + rule;
  const double clock = target.clock_hz;
  return target.target + ": " + best->configuration + ", the cheapest by its worst of " +
         std::to_string(best->solves) + " solves (" + fmt(best->max_instructions) +
         " instructions, at least " + fmt(1e3 * best->max_instructions / clock) + " ms at " +
         fmt(clock / 1e6) + " MHz) of the configurations that " + rule;
}

void add_target(EmbeddedView& view, const record::EmbeddedTarget& t) {
  for (const record::EmbeddedConfiguration& c : t.configurations) {
    view.solves.push_back({t.target, c.configuration, fmt(c.median_instructions),
                           fmt(c.max_instructions), fmt(c.max_iterations), fmt(1e3 * c.max_time_s),
                           percent(c.max_share_of_ts), c.fits ? "yes" : "no",
                           std::to_string(c.passed) + "/" + std::to_string(c.solves)});
  }
  const record::EmbeddedMemory& m = t.memory;
  view.memory.push_back({t.target, t.qemu_machine, t.fpu, kib(m.flash_bytes), kib(m.ram_bytes()),
                         kib(m.static_ram_bytes), kib(m.solver_storage_bytes),
                         kib(m.peak_stack_bytes), fmt(m.sbrk_calls_after_setup)});
  for (const record::EmbeddedProblemSet& set : t.problem_sets) {
    if (!set.left_out.empty())
      view.left_out.push_back(t.target + ", " + set.name + ": " + set.left_out);
  }
  view.picks.push_back(pick(t));
  view.share_of_ts = t.share_of_ts;
}

}  // namespace

EmbeddedView collect_embedded(const ResultsFolder& results) {
  EmbeddedView view;
  for (const record::EmbeddedTarget& target : results.embedded_targets) add_target(view, target);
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
      "The folder's problem sets solved on the bare-metal targets under QEMU (-icount "
      "shift=0): coordinate_newton is the paper's 10 sweeps, each configuration warm and cold. "
      "projected_newton single cold deadline is that solve given a deadline on SysTick, which "
      "must stop it: its check passes where it stopped after the deadline, as time_limit. "
      "Instructions come from SysTick, calibrated by two loops of known length. The time "
      "takes one instruction a cycle at the stated clock: a lower bound, since QEMU counts "
      "instructions, not cycles (no pipeline, cache or flash wait states). A configuration "
      "fits when each solve takes at most " +
      fmt(100 * view.share_of_ts) +
      " % of its own instance's Ts. RAM is the firmware's static data, the solvers' storage "
      "(allocated at the set-up) and the peak stack (where projected_newton's fixed-size "
      "storage lives); it leaves out the harness's own buffers of instances and answers. Every "
      "answer is checked on the host (docs/embedded.md).");
  c.doc.table(
      {"target", "configuration", "median instructions", "max instructions", "max iterations",
       "max time (ms, lower bound)", "max share of Ts", "fits", "host checks passed"},
      view.solves);
  c.doc.table({"target", "QEMU machine", "FPU", "flash", "RAM", "static", "solvers' storage",
               "peak stack", "heap growth after set-up"},
              view.memory);
  if (!view.left_out.empty()) {
    c.doc.paragraph("Left out of the target runs: " + join(view.left_out, "; ") + ".");
  }
  c.doc.paragraph("Per target, " + join(view.picks, "; ") + ".");
}

}  // namespace hst::report::detail
