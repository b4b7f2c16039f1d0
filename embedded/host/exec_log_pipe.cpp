#include "embedded/host/exec_log_pipe.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace hst::embedded {
namespace {

namespace fs = std::filesystem;

constexpr int kPipeBytes = 1 << 20;
constexpr auto kRefill = std::chrono::milliseconds(2);

}  // namespace

ExecLogPipe::ExecLogPipe(const fs::path& dir) : dir_(fs::absolute(dir)) {
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  if (::mkfifo(path().c_str(), 0600) != 0) {
    throw std::runtime_error("cannot make the FIFO " + path().string() + ": " +
                             std::strerror(errno));
  }
  reader_fd_ = ::open(path().c_str(), O_RDONLY | O_NONBLOCK);
  keeper_fd_ = ::open(path().c_str(), O_WRONLY | O_NONBLOCK);
  if (reader_fd_ < 0 || keeper_fd_ < 0) {
    if (reader_fd_ >= 0) ::close(reader_fd_);
    if (keeper_fd_ >= 0) ::close(keeper_fd_);
    throw std::runtime_error("cannot open " + path().string() + ": " + std::strerror(errno));
  }
  ::fcntl(reader_fd_, F_SETFL, ::fcntl(reader_fd_, F_GETFL) & ~O_NONBLOCK);
  ::fcntl(reader_fd_, F_SETPIPE_SZ, kPipeBytes);  // best effort: fewer wake-ups
  thread_ = std::thread([this] { read_all(); });
}

ExecLogPipe::~ExecLogPipe() {
  close_keeper();
  if (thread_.joinable()) thread_.join();
  ::close(reader_fd_);
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

InstructionMix ExecLogPipe::finish() {
  close_keeper();
  thread_.join();
  if (failure_) std::rethrow_exception(failure_);
  return reader_.mix();
}

void ExecLogPipe::close_keeper() {
  if (keeper_fd_ >= 0) ::close(keeper_fd_);
  keeper_fd_ = -1;
}

void ExecLogPipe::read_all() {
  std::string buffer;
  std::vector<char> chunk(kPipeBytes);
  try {
    for (;;) {
      const ssize_t got = ::read(reader_fd_, chunk.data(), chunk.size());
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      buffer.append(chunk.data(), static_cast<std::size_t>(got));
      std::size_t start = 0;
      for (std::size_t end; (end = buffer.find('\n', start)) != std::string::npos; start = end + 1)
        reader_.line(std::string_view(buffer).substr(start, end - start));
      buffer.erase(0, start);
      // QEMU writes line by line: let the pipe fill rather than wake for each line.
      if (got < static_cast<ssize_t>(chunk.size())) std::this_thread::sleep_for(kRefill);
    }
  } catch (...) {
    failure_ = std::current_exception();
    while (::read(reader_fd_, chunk.data(), chunk.size()) > 0) {  // QEMU must not block
    }
  }
}

}  // namespace hst::embedded
