// What the fuzz targets share: the readers' expected failures, which are
// the only exceptions a reader may throw on any input. Anything else (an
// uncaught exception, an abort, a sanitizer report) is a finding.
#pragma once

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config_error.hpp"

namespace hst::fuzzing {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder of this process's own, emptied for each input.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() /
                                       ("hstbench-fuzz-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

// Runs `read`; a ConfigError or a YAML syntax error is the expected answer to bad input.
template <typename Read>
void expect_only_config_errors(Read&& read) {
  try {
    read();
  } catch (const ConfigError&) {
  } catch (const YAML::ParserException&) {
  }
}

}  // namespace hst::fuzzing
