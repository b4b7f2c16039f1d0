// Cycles from an executed instruction mix (instruction_mix.hpp), per target
// part: each class's cycles, the refill of a taken branch, and flash wait
// states (docs/embedded.md, "Cycles"). Nominal takes the code and literals
// from a prefetch buffer or cache that hits; pessimistic pays the part's
// flash wait states on every taken branch and every literal load, and the
// worst refill. Neither models dual issue, stalls on results or bus
// contention: estimates, stated as such.
#pragma once

#include <array>
#include <string>

#include "embedded/host/instruction_mix.hpp"

namespace hst::embedded {

struct CycleModel {
  std::string part;                                  // the part the clock and wait states are of
  std::array<double, kInstructionClasses> cycles{};  // each instruction's, refill aside
  double per_multiple_word = 1;                      // LDM and the like: cycles + this a word
  double refill = 1, refill_pessimistic = 1;         // a taken branch's extra cycles
  double flash_wait_states = 0;                      // pessimistic only
};

// The model of a target (cortex-m4f, cortex-m7); throws for another name.
const CycleModel& cycle_model(const std::string& target);

struct Cycles {
  double nominal = 0, pessimistic = 0;
};
// Throws std::runtime_error when the mix holds a class the part cannot
// execute (double-precision FPU instructions on the M4F).
Cycles cycles_of(const SectionMix& mix, const CycleModel& model);

}  // namespace hst::embedded
