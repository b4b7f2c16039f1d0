// The files the host and the target harness exchange through semihosting:
// a problem set's instances in, the answers out. Every field is a double, so
// that x86-64 and the Arm EABI lay the records out alike; enums and counts
// are stored as their integer values.
#pragma once

#include <cstdint>

namespace hst::embedded {

// The records' capacity: a controller in the loop runs horizons up to
// N = 20 (pil_link.hpp; beyond N = 10 projected_newton takes the Riccati
// step in storage allocated at the set-up). The harness solves up to N = 10
// (20 inputs), in the projected_newton minimiser's fixed-size storage.
inline constexpr int kMaxHorizon = 20;
inline constexpr int kHarnessMaxHorizon = 10;
inline constexpr double kInstancesMagic = 0x485354494E53;  // "HSTINS"
inline constexpr double kAnswersMagic = 0x48535441534E;    // "HSTASN"
inline constexpr double kVersion = 5;

// The target a harness was built for (its preset's toolchain file), written
// into its answers; the numbers are the host's, never reordered.
enum class TargetBuild { kCortexM4F = 1, kCortexM7 = 2 };

struct InstancesHeader {
  double magic = kInstancesMagic;
  double version = kVersion;
  double count = 0;
};

struct InstanceRecord {
  double parameters[12];  // in the order of for_each_parameter (core/parameters.hpp)
  double objective, pressure_term, pressure_unit, discretisation;
  double weights[7];  // w1, w2, w3, w4, p, w_du_M, w_du_P
  double horizon, sampling_time_s;
  double omega_P, q_U, tau_U;
  double x0[4];
  double previous_input[2];
  double reference[kMaxHorizon];
  double initial_guess[2 * kMaxHorizon];  // the warm start
};

// The solver configurations the harness runs, each warm and cold.
enum class TargetSolver { kCoordinateNewton = 0, kProjectedNewton = 1 };
inline constexpr int kConfigurations = 4;  // 2 solvers x 2 precisions
// Each instance's answers: every configuration warm and cold, then
// projected_newton single cold stopped by a deadline of kDeadlineTicks on
// the target's own counter (the deadline's test: a status of time_limit).
inline constexpr int kAnswersPerInstance = kConfigurations * 2 + 1;
inline constexpr double kDeadlineTicks = 500;  // 20k instructions, under one cold solve

struct AnswersHeader {
  double magic = kAnswersMagic;
  double version = kVersion;
  double count = 0;      // answer records that follow
  double built_for = 0;  // TargetBuild
  // SysTick ticks of two loops of known length (calibration.hpp).
  double calibration_ticks[2] = {0, 0};
  double calibration_instructions[2] = {0, 0};
  double peak_stack_bytes = 0;   // painted stack found touched
  double solver_heap_bytes = 0;  // the solvers' storage alone
  double heap_bytes_at_end = 0;
  double sbrk_after_setup = 0;  // calls to _sbrk after the set-up
};

struct AnswerRecord {
  double instance, solver, single, warm;  // indices and flags
  double status;                          // SolveStatus
  double iterations;
  double ticks;           // SysTick ticks around the solve
  double mallocs;         // malloc calls inside the solve
  double deadline_ticks;  // the solve's deadline on SysTick, 0 for none
  double u[2 * kMaxHorizon];
};

}  // namespace hst::embedded
