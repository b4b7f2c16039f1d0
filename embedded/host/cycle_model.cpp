#include "embedded/host/cycle_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hst::embedded {
namespace {

using C = InstructionClass;
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();  // not executable

constexpr int at(C c) { return static_cast<int>(c); }

// Cortex-M4 TRM (r0p1), "Instruction set summary" and the FPU's: one cycle
// for data processing and MUL, 2 for a load or store (1 when it follows
// another), 1 + N for LDM/STM and LDRD/STRD, 2 for MLA, 1 for the long
// multiplies, 2-12 for a divide (12 taken), 1 + P for a taken branch with
// P 1-3 (2 nominal, 3 pessimistic). FPU: 1 for VADD/VSUB/VMUL, 3 for the
// multiply-accumulates, 14 for VDIV and VSQRT, 2 for VMOV of a register
// pair; no double precision. An STM32F4 at 168 MHz needs 5 flash wait
// states, hidden by its ART accelerator when it hits.
CycleModel cortex_m4() {
  CycleModel m;
  m.part = "STM32F4 (Cortex-M4F) at 168 MHz, 5 flash wait states";
  m.cycles.fill(1);
  m.cycles[at(C::kMemory)] = 2;
  m.cycles[at(C::kMemoryDouble)] = 3;
  m.cycles[at(C::kMultiplyAccumulate)] = 2;
  m.cycles[at(C::kDivide)] = 12;
  m.cycles[at(C::kFpTransferPair)] = 2;
  m.cycles[at(C::kFpMultiplyAccumulate)] = 3;
  m.cycles[at(C::kFpDivide)] = 14;
  m.cycles[at(C::kFpDoubleArithmetic)] = kNone;
  m.cycles[at(C::kFpDoubleMultiplyAccumulate)] = kNone;
  m.cycles[at(C::kFpDoubleDivide)] = kNone;
  m.per_multiple_word = 1;
  m.refill = 2;
  m.refill_pessimistic = 3;
  m.flash_wait_states = 5;
  return m;
}

// Arm publishes no instruction timing for the Cortex-M7. Taken here, single
// issue (dual issue would lower the figure, to about half at best): one
// cycle for data processing, loads and stores from a cache or TCM that
// hits, the multiplies and single-precision FPU operations, LDM moving two
// words a cycle on its 64-bit bus; 12 for an integer divide, 14 for VDIV
// and VSQRT in single and 29 in double, 2 for a double multiply-accumulate;
// a taken branch 1 extra cycle when predicted, 8 when not (its pipeline's
// refill). An STM32F7 at 216 MHz needs 7 flash wait states.
CycleModel cortex_m7() {
  CycleModel m;
  m.part = "STM32F7 (Cortex-M7) at 216 MHz, 7 flash wait states";
  m.cycles.fill(1);
  m.cycles[at(C::kDivide)] = 12;
  m.cycles[at(C::kFpDivide)] = 14;
  m.cycles[at(C::kFpDoubleMultiplyAccumulate)] = 2;
  m.cycles[at(C::kFpDoubleDivide)] = 29;
  m.per_multiple_word = 0.5;
  m.refill = 1;
  m.refill_pessimistic = 8;
  m.flash_wait_states = 7;
  return m;
}

}  // namespace

const CycleModel& cycle_model(const std::string& target) {
  static const CycleModel m4 = cortex_m4(), m7 = cortex_m7();
  if (target == "cortex-m4f") return m4;
  if (target == "cortex-m7") return m7;
  throw std::runtime_error("no cycle model for the target '" + target + "'");
}

Cycles cycles_of(const SectionMix& mix, const CycleModel& model) {
  double issue = mix.multiple_words * model.per_multiple_word;
  for (int i = 0; i < kInstructionClasses; ++i) {
    if (mix.counts[i] == 0) continue;
    if (std::isnan(model.cycles[i])) {
      throw std::runtime_error("the mix holds instructions " + model.part + " cannot execute");
    }
    issue += mix.counts[i] * model.cycles[i];
  }
  return {.nominal = issue + mix.taken_branches * model.refill,
          .pessimistic = issue + mix.taken_branches * model.refill_pessimistic +
                         (mix.taken_branches + mix.literal_loads) * model.flash_wait_states};
}

}  // namespace hst::embedded
