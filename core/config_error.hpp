// The one exception type for bad configuration or bad input: it carries the
// location (file, YAML path, line) so the command line can print one clear
// message and exit with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace hst {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string path, const std::string& what)
      : std::runtime_error(path.empty() ? what : path + ": " + what),
        path_(std::move(path)),
        detail_(what) {}

  const std::string& path() const { return path_; }
  const std::string& detail() const { return detail_; }  // what(), without the path

 private:
  std::string path_;
  std::string detail_;
};

}  // namespace hst
