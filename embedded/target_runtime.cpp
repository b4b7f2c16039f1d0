// Start-up, heap and counters of the bare-metal harness: the vector table
// QEMU reads at reset, the FPU switched on, .bss cleared, constructors run,
// the harness; _sbrk failing after the set-up; malloc counted (linked with --wrap=_malloc_r).
#include "embedded/target_runtime.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdlib>

#include "embedded/semihosting.hpp"

extern "C" {
extern std::uint32_t __stack_top, __stack_bottom, __bss_start__, __bss_end__;
extern char __heap_start, __heap_limit;
void __libc_init_array();
int harness_main();  // harness.cpp: C++ forbids calling main itself
void reset_handler();
struct _reent;
void* __real__malloc_r(_reent* reent, std::size_t size);
}

namespace hst::embedded {
namespace {

constexpr std::uint32_t kPaint = 0xC0FFEE11u;
char* heap_end = &__heap_start;
bool set_up = false;
std::uint32_t calls_after_setup = 0;
std::uint32_t mallocs = 0;

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

[[noreturn]] void fault_handler() {
  print("hst_target: fault");
  exit_with(3);
}

// Paints the stack from its bottom to a little below the current frame.
[[gnu::noinline]] void paint_stack() {
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  auto* below = reinterpret_cast<volatile std::uint32_t*>(sp - 256);
  for (volatile std::uint32_t* p = &__stack_bottom; p < below; ++p) *p = kPaint;
}

}  // namespace

void start_tick_counter() {
  reg(0xE000E014) = 0xFFFFFF;  // SYST_RVR: the full 24 bits
  reg(0xE000E018) = 0;         // SYST_CVR: reload now
  reg(0xE000E010) = 0x5;       // SYST_CSR: enabled, processor clock, no interrupt
}

std::uint32_t ticks_now() { return reg(0xE000E018); }

std::uint32_t marked_ticks_up() {
  hst_mix_iteration_mark();
  return ticks_up();
}

void end_of_setup() { set_up = true; }
std::uint32_t heap_bytes() { return static_cast<std::uint32_t>(heap_end - &__heap_start); }
std::uint32_t sbrk_calls_after_setup() { return calls_after_setup; }
std::uint32_t malloc_calls() { return mallocs; }

std::uint32_t peak_stack_bytes() {
  const std::uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == kPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

void run_known_loop(std::uint32_t iterations, int per_iteration) {
  if (per_iteration == 2) {
    asm volatile("1: subs %0, #1\n bne 1b" : "+r"(iterations) : : "cc");
  } else {
    asm volatile("1: nop\n subs %0, #1\n bne 1b" : "+r"(iterations) : : "cc");
  }
}

void calibrate(double ticks[2], double instructions[2]) {
  const std::uint32_t lengths[2][2] = {{1000000, 2}, {700000, 3}};
  for (int k = 0; k < 2; ++k) {
    const std::uint32_t start = ticks_now();
    run_known_loop(lengths[k][0], static_cast<int>(lengths[k][1]));
    ticks[k] = ticks_between(start, ticks_now());
    instructions[k] = double(lengths[k][0]) * lengths[k][1];
  }
}

}  // namespace hst::embedded

using namespace hst::embedded;

extern "C" {

void* _sbrk(std::ptrdiff_t increment) {
  if (set_up) {
    ++calls_after_setup;
    errno = ENOMEM;
    return reinterpret_cast<void*>(-1);
  }
  if (heap_end + increment > &__heap_limit) {
    errno = ENOMEM;
    return reinterpret_cast<void*>(-1);
  }
  char* previous = heap_end;
  heap_end += increment;
  return previous;
}

// malloc and memalign (Eigen's aligned new) both end here.
void* __wrap__malloc_r(_reent* reent, std::size_t size) {
  ++mallocs;
  return __real__malloc_r(reent, size);
}

// Out of line and not folded together: each must keep an entry of its own.
__attribute__((noinline)) void hst_mix_step_begins() { asm volatile("" ::: "memory"); }
__attribute__((noinline)) void hst_mix_step_ends() { asm volatile("nop" ::: "memory"); }
__attribute__((noinline)) void hst_mix_iteration_mark() { asm volatile("nop\n nop" ::: "memory"); }

void _exit(int code) { exit_with(code); }
// crtbegin.o's, left out with the start files: the handle atexit registers under.
void* __dso_handle = &__dso_handle;
void _init() {}
void _fini() {}

void reset_handler() {
  reg(0xE000ED88) |= 0xFu << 20;  // CPACR: CP10 and CP11, the FPU, full access
  asm volatile("dsb\n isb" ::: "memory");
  for (std::uint32_t* p = &__bss_start__; p < &__bss_end__; ++p) *p = 0;
  paint_stack();
  __libc_init_array();
  exit(harness_main());
}

// Initial stack pointer, reset, then NMI to SysTick: every fault ends the run.
using Handler = void (*)();
[[gnu::section(".vectors"), gnu::used]] const Handler vector_table[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    reset_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,
    fault_handler,
    nullptr,
    fault_handler,
    fault_handler};

}  // extern "C"
