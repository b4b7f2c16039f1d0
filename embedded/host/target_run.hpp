// The host side of a target run (`hstbench embedded`): a results folder's
// problem sets written for the harness (instance_blob.hpp), the harness run
// under QEMU with -icount shift=0, its answers read back, every answer
// checked on the host, and embedded/<target>.csv and .json written into the
// folder (docs/embedded.md).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "embedded/instance_blob.hpp"

namespace hst::embedded {

struct TargetSpec {
  std::string name;     // cortex-m4f, cortex-m7
  std::string machine;  // QEMU's -M
  double clock_hz;      // the stated clock of the time figures
  std::string fpu;      // what the FPU computes in hardware
  TargetBuild build;    // what its harness says it was built for
};

// Throws ConfigError for a name that is not a target.
const TargetSpec& target_spec(const std::string& name);
// The target whose harness writes `build` into its answers, or nullptr.
const TargetSpec* target_built_as(double build);

// QEMU running `elf` on the target's board: -icount shift=0 (one
// instruction a nanosecond of virtual time, SysTick driven by it),
// semihosting on, no monitor or serial port.
std::vector<std::string> qemu_command(const TargetSpec& target, const std::string& qemu,
                                      const std::filesystem::path& elf);

// text, data and bss of an ELF, by the toolchain's size tool (`size -B`).
// Throws std::runtime_error when the tool fails or prints no sizes.
std::array<double, 3> elf_sections(const std::string& size_tool, const std::filesystem::path& elf);

struct TargetRunOptions {
  std::filesystem::path results;  // a results folder with problem_sets/
  std::filesystem::path elf;      // the harness, built by the target's preset
  std::string qemu = "qemu-system-arm";
  std::string size_tool = "arm-none-eabi-size";
  int limit = 0;    // at most this many instances a set (0: all)
  int horizon = 0;  // the instances of this N (0: the first set's first of N <= kHarnessMaxHorizon)
  int timeout_s = 3600;
};

struct TargetRunSummary {
  int answers = 0;
  int passed = 0;
  std::filesystem::path csv, json;
};

// Throws std::runtime_error when the harness cannot run or its answers
// cannot be read, and ConfigError when the folder is locked or read-only
// (before QEMU runs); answers that fail their check are recorded, not
// thrown. Every problem set is either run or named as left out, with why.
TargetRunSummary run_on_target(const TargetSpec& target, const TargetRunOptions& options);

}  // namespace hst::embedded
