// A lock on a results folder, held for as long as the object lives, so that
// two hstbench processes never write one folder: run and resume hold it
// exclusively, merge holds its shards shared (no shard is merged while it
// runs). It is an flock(2) on <folder>/.lock, so the kernel releases it when
// the process ends, kill -9 included: no stale lock is ever left behind.
#pragma once

#include <filesystem>

namespace hst {

class FolderLock {
 public:
  enum class Mode { kExclusive, kShared };
  static constexpr const char* kFileName = ".lock";

  // Creates the folder (exclusive mode). Throws ConfigError when another
  // process holds the lock, and when the folder cannot be created or is not
  // writable. A shared lock on a folder without a lock file is a no-op:
  // nothing has ever run there.
  FolderLock(const std::filesystem::path& folder, Mode mode);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace hst
