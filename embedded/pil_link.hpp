// Processor in the loop: what the host and the controller firmware
// (controller.cpp) exchange. The set-up comes in a file (pil_setup.bin);
// then per sampling step the host writes a request to the FIFO
// `to_target` and reads the reply from `from_target`, both through
// semihosting. Every field is a double, as in instance_blob.hpp. Under
// -icount shift=0 the wait on a FIFO executes no instruction, so it moves
// no tick of the target's clock.
#pragma once

#include "embedded/instance_blob.hpp"

namespace hst::embedded {

inline constexpr double kPilMagic = 0x48535450494C;  // "HSTPIL"
inline constexpr double kPilVersion = 3;

struct PilSetup {
  double magic = kPilMagic;
  double version = kPilVersion;
  double built_for = 0;    // the TargetBuild the host expects
  InstanceRecord problem;  // the OCP's fixed part; its step values are the first step's
  double solver = 0;       // TargetSolver
  double single = 0;       // the solve in float
  double warm_enabled = 1, warm_shifted = 1, shift = 0;  // WarmStart, Shift as its integer
  double max_iterations = 0;                             // the cap of one solve
  // A solve's deadline in the target's cycles, counted as instructions
  // (SysTick under -icount): the firmware converts it by its calibration. 0: none.
  double deadline_instructions = 0;
  // A replay's calibration, taken from its first run's first reply instead
  // of running the loops again: 0 ticks for none (pil_run.cpp).
  double calibration_ticks[2] = {0, 0};
  double calibration_instructions[2] = {0, 0};
  // UkfOptions, SI; the initial estimate x_e(0).
  double ukf_alpha = 1, ukf_beta = 2, ukf_kappa = 0, ukf_discretisation = 0;
  double process_std[6], initial_std[6];
  double sigma_dp_Pa = 0, sigma_omega_rad_s = 0;
  double estimate_x0[6];
};

struct PilRequest {
  double step = 0;             // k; negative: the run is over
  double has_measurement = 0;  // none at k = 0
  double y[2] = {0, 0};        // dp (Pa), omega_M (rad/s) at the end of the last interval
  double omega_P = 0;
  double reference[kMaxHorizon];  // r(t + i Ts), i = 1..N
};

struct PilReply {
  double step = 0;
  double estimate_finite = 1;  // 0: nothing was solved, the input held
  double input[2] = {0, 0};    // to hold over the next Ts
  double status = 0;           // SolveStatus of the step's solve
  double iterations = 0;
  double cost = 0;  // J at the answer, in the solve's precision
  double estimate[6];
  double step_ticks = 0;   // SysTick ticks of the whole step
  double solve_ticks = 0;  // of the solve alone
  // The solve's iterations (solvers/solver.hpp, IterationProbe): the
  // longest one's ticks and all of theirs; the rest of the step is its
  // fixed part (estimator, update, the solve's set-up and shift).
  double iteration_ticks_max = 0, iteration_ticks_total = 0;
  double mallocs = 0;           // malloc calls in the step
  double peak_stack_bytes = 0;  // painted stack found touched, so far
  double heap_bytes = 0;        // the heap so far: the kernel's storage after the first step
  double u[2 * kMaxHorizon];
  // The firmware's calibration loops at start-up (target_runtime.hpp).
  double calibration_ticks[2] = {0, 0};
  double calibration_instructions[2] = {0, 0};
};

}  // namespace hst::embedded
