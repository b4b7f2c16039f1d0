// Processor in the loop: a closed-loop run whose controller, the control
// kernel of the controller firmware (embedded/controller.cpp), runs on a
// target under QEMU, while the CVODE plant runs here. Each step passes the
// measurement and the reference window over a FIFO and takes the input
// back (embedded/pil_link.hpp). The run is an ordinary closed-loop result;
// each step also has the target's instructions for the whole step and for
// its solve.
#pragma once

#include <filesystem>
#include <string>

#include "embedded/host/target_run.hpp"
#include "experiments/closed_loop.hpp"

namespace hst::embedded {

struct PilOptions {
  std::filesystem::path firmware;  // hst_controller.elf, built by the target's preset
  std::filesystem::path dir;       // for the link's files and QEMU's log; made, then removed
  std::string qemu = "qemu-system-arm";
  std::string size_tool = "arm-none-eabi-size";
  int timeout_s = 600;  // for the whole run
  // The first steps replayed under QEMU's exec log for the instruction mix
  // and the cycle estimate (cycle_model.hpp); 0: none.
  int mix_steps = 10;
};

// The controller's firmware in the target's build under `build_root`:
// build/<target>/embedded/hst_controller_<solver>_<precision>.elf, one a
// configuration (embedded/CMakeLists.txt); projected_newton's _long.elf
// for N > 10.
std::filesystem::path controller_firmware(const TargetSpec& target,
                                          const std::filesystem::path& build_root,
                                          const Controller& controller);

// Throws std::runtime_error when QEMU cannot run the firmware, the link
// breaks, or a step after the first allocates. The result's footprint is
// the firmware's: flash and static RAM from its ELF, the kernel's storage
// (the heap after the first step) and the peak stack from the target.
ClosedLoopResult run_closed_loop_on_target(const Scenario& scenario, const Controller& controller,
                                           unsigned seed, const TargetSpec& target,
                                           const PilOptions& options,
                                           const ClosedLoopHooks& hooks = {});

}  // namespace hst::embedded
