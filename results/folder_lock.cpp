#include "results/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/config_error.hpp"

namespace hst {
namespace {

namespace fs = std::filesystem;

// The pid the holder wrote into the lock file, for the message.
std::string holder(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  return n > 0 ? " (pid " + std::string(text, static_cast<std::size_t>(n)) + ")" : "";
}

}  // namespace

FolderLock::FolderLock(const fs::path& folder, Mode mode) {
  const fs::path file = folder / kFileName;
  if (mode == Mode::kShared) {
    fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) return;
  } else {
    std::error_code error;
    if (fs::exists(folder, error) && !fs::is_directory(folder, error)) {
      throw ConfigError(folder.string(), "exists and is not a folder");
    }
    fs::create_directories(folder, error);
    if (error) throw ConfigError(folder.string(), "cannot create the folder: " + error.message());
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw ConfigError(folder.string(), std::string("cannot write here: ") + std::strerror(errno));
    }
  }
  if (::flock(fd_, (mode == Mode::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const std::string who = holder(fd_);
    ::close(fd_);
    throw ConfigError(folder.string(), "is in use by another hstbench" + who +
                                           "; wait for it to end, or use another folder");
  }
  if (mode == Mode::kExclusive) {
    const std::string pid = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) != 0 ||
        ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw ConfigError(folder.string(), "cannot write here: " + reason);
    }
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace hst
