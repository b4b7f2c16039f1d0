// A program run without a shell (QEMU, the toolchain's size tool): its
// arguments passed as they are, its output to a file, a time limit, and an
// outcome in words.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hst::embedded {

struct ProgramOutcome {
  bool ok = false;      // exited with status 0
  std::string outcome;  // "exited with status 3", "timed out after 10 s", ...
};

// A program started and not yet waited for.
struct RunningProgram {
  int pid = -1;         // -1: not running (never started, or ended)
  std::string failure;  // why it did not start, or how it ended
};

// Starts argv[0] (found on PATH) in `dir` with stdout and stderr to `log`.
RunningProgram start_program(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                             const std::filesystem::path& log);
// Its outcome once it has ended (reaped), else nothing.
std::optional<ProgramOutcome> has_ended(RunningProgram& program);
// Kills and reaps it, if it still runs.
void stop_program(RunningProgram& program);

// Runs argv[0] (found on PATH) in `dir` with stdout and stderr to `log`,
// killed after `timeout_s` seconds.
ProgramOutcome run_program(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                           const std::filesystem::path& log, int timeout_s);

// The last `lines` lines of a text file, "" when it cannot be read.
std::string last_lines(const std::filesystem::path& file, int lines);

}  // namespace hst::embedded
