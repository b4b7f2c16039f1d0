#include "embedded/host/program_run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

namespace hst::embedded {

namespace {

// In the child: never returns. 127 tells the parent that exec failed, and
// the reason is in the log.
[[noreturn]] void exec_child(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                             const std::filesystem::path& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) ::_exit(126);
  if (::chdir(dir.c_str()) != 0) {
    const std::string m = "cannot enter " + dir.string() + ": " + std::strerror(errno) + "\n";
    (void)!::write(2, m.data(), m.size());
    ::_exit(126);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execvp(args[0], args.data());
  const std::string m = "cannot run '" + argv[0] + "': " + std::strerror(errno) + "\n";
  (void)!::write(2, m.data(), m.size());
  ::_exit(127);
}

std::string described(int status) {
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == 127) return "could not be started";
    return "exited with status " + std::to_string(code);
  }
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

}  // namespace

RunningProgram start_program(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                             const std::filesystem::path& log) {
  if (argv.empty() || argv[0].empty()) return {-1, "has no program name"};
  const pid_t pid = ::fork();
  if (pid < 0) return {-1, std::string("could not fork: ") + std::strerror(errno)};
  if (pid == 0) exec_child(argv, dir, log);
  return {pid, ""};
}

std::optional<ProgramOutcome> has_ended(RunningProgram& program) {
  if (program.pid < 0) return ProgramOutcome{false, program.failure};
  int status = 0;
  const pid_t done = ::waitpid(program.pid, &status, WNOHANG);
  if (done == 0 || (done < 0 && errno == EINTR)) return std::nullopt;
  program.pid = -1;
  if (done < 0) return ProgramOutcome{false, std::string("lost: ") + std::strerror(errno)};
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  program.failure = ok ? "exited with status 0" : described(status);
  return ProgramOutcome{ok, program.failure};
}

void stop_program(RunningProgram& program) {
  if (program.pid < 0) return;
  ::kill(program.pid, SIGKILL);
  ::waitpid(program.pid, nullptr, 0);
  program.pid = -1;
  program.failure = "was stopped";
}

ProgramOutcome run_program(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                           const std::filesystem::path& log, int timeout_s) {
  RunningProgram program = start_program(argv, dir, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  for (auto pause = std::chrono::milliseconds(1);;
       pause = std::min(2 * pause, decltype(pause)(50))) {
    if (const std::optional<ProgramOutcome> outcome = has_ended(program)) return *outcome;
    if (std::chrono::steady_clock::now() > deadline) {
      stop_program(program);
      return {false, "timed out after " + std::to_string(timeout_s) + " s"};
    }
    std::this_thread::sleep_for(pause);
  }
}

std::string last_lines(const std::filesystem::path& file, int lines) {
  std::ifstream in(file);
  std::deque<std::string> kept;
  for (std::string line; std::getline(in, line);) {
    kept.push_back(line);
    if (static_cast<int>(kept.size()) > lines) kept.pop_front();
  }
  std::string out;
  for (const std::string& line : kept) out += (out.empty() ? "" : "\n") + line;
  return out;
}

}  // namespace hst::embedded
