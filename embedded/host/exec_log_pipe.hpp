// QEMU's exec log (-d in_asm,exec,nochain -D PATH) through a FIFO, read as
// it comes by a thread of its own into an ExecLogReader (instruction_mix.hpp):
// the log of a few steps is hundreds of megabytes. A write end of its own
// keeps the FIFO open until finish(), so that end of file means QEMU has
// ended and the log is whole.
#pragma once

#include <exception>
#include <filesystem>
#include <thread>

#include "embedded/host/instruction_mix.hpp"

namespace hst::embedded {

class ExecLogPipe {
 public:
  // Makes `dir` (emptied) and the FIFO in it; QEMU runs in another folder,
  // so the FIFO's path is absolute. Throws std::runtime_error.
  explicit ExecLogPipe(const std::filesystem::path& dir);
  ~ExecLogPipe();
  ExecLogPipe(const ExecLogPipe&) = delete;
  ExecLogPipe& operator=(const ExecLogPipe&) = delete;

  std::filesystem::path path() const { return dir_ / "exec.log"; }
  // Once QEMU has ended: the mix, or rethrows what went wrong reading it.
  InstructionMix finish();

 private:
  void close_keeper();
  void read_all();

  std::filesystem::path dir_;
  int reader_fd_ = -1, keeper_fd_ = -1;
  ExecLogReader reader_;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace hst::embedded
