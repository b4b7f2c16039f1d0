// What the bare-metal harness needs from its runtime (target_runtime.cpp):
// the SysTick counter QEMU drives from the instruction count, the heap lock
// and its counters, and the painted stack.
#pragma once

#include <cstdint>

namespace hst::embedded {

// SysTick runs from the processor clock; under -icount shift=0 QEMU
// advances it by a fixed number of instructions per tick (calibrated).
void start_tick_counter();
std::uint32_t ticks_now();  // counts down, 24 bits
inline constexpr std::uint32_t kTickMask = 0xFFFFFFu;
inline std::uint32_t ticks_between(std::uint32_t start, std::uint32_t end) {
  return (start - end) & kTickMask;
}
// The same counter counting up, modulo 2^24 (kTickMask + 1): a solve's
// TickDeadline (solvers/solver.hpp) reads it.
inline std::uint32_t ticks_up() { return kTickMask - ticks_now(); }

// After end_of_setup(), _sbrk fails (returns -1) and counts the attempt:
// the heap no longer grows.
void end_of_setup();
std::uint32_t heap_bytes();
std::uint32_t sbrk_calls_after_setup();
std::uint32_t malloc_calls();  // every allocation, before and after the lock

// The stack below the caller is painted at start-up; the deepest word
// touched since then, as bytes from the top of the stack.
std::uint32_t peak_stack_bytes();

// Marks for the host's instruction mix (embedded/host/instruction_mix.hpp):
// functions that do nothing, whose entries QEMU's exec log names. The
// firmware calls them where a step begins and ends and at each iteration
// mark of its solve.
extern "C" void hst_mix_step_begins();
extern "C" void hst_mix_step_ends();
extern "C" void hst_mix_iteration_mark();
// ticks_up() after the iteration mark: an IterationProbe's clock that marks the mix too.
std::uint32_t marked_ticks_up();

// A loop of `iterations` x `per_iteration` (2 or 3) instructions, for the
// calibration: the conversion from ticks to instructions.
void run_known_loop(std::uint32_t iterations, int per_iteration);
// Two such loops: their ticks and instructions, for the host to convert.
void calibrate(double ticks[2], double instructions[2]);

}  // namespace hst::embedded
