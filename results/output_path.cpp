#include "results/output_path.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/config_error.hpp"

namespace hst {
namespace fs = std::filesystem;
namespace {

// Creates and removes a file in `folder`; returns the error, or "".
std::string probe(const fs::path& folder) {
  std::string name = (folder / ".hstbench-probe-XXXXXX").string();
  std::vector<char> buffer(name.begin(), name.end());
  buffer.push_back('\0');
  const int fd = ::mkstemp(buffer.data());
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(buffer.data());
  return "";
}

}  // namespace

void check_output_path(const fs::path& path, OutputKind kind) {
  if (path.empty()) throw ConfigError("output", "no path given");
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  if (error) throw ConfigError(path.string(), "cannot be resolved: " + error.message());
  const fs::file_status status = fs::status(absolute, error);
  if (fs::exists(status)) {
    if (kind == OutputKind::kFolder && !fs::is_directory(status)) {
      throw ConfigError(path.string(), "exists and is not a folder");
    }
    if (kind == OutputKind::kFile && fs::is_directory(status)) {
      throw ConfigError(path.string(), "is a folder; name a file");
    }
  }
  // The folder the target lives in (a folder target holds its own files).
  fs::path holder =
      kind == OutputKind::kFolder && fs::is_directory(status) ? absolute : absolute.parent_path();
  while (!fs::exists(holder, error) && holder.has_relative_path()) holder = holder.parent_path();
  if (!fs::is_directory(holder, error)) {
    throw ConfigError(path.string(), holder.string() + " is not a folder");
  }
  if (const std::string reason = probe(holder); !reason.empty()) {
    throw ConfigError(path.string(), "cannot write in " + holder.string() + ": " + reason);
  }
}

}  // namespace hst
