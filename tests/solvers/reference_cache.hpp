// The instance set's references (instance_set.hpp) cost a best-known
// search and multi-starts of Ipopt and projected_newton: seconds in
// release, minutes under the sanitizers, and ctest runs every test in a
// process of its own. Each is computed once per build of the test binary
// and kept beside it (<binary>.<name>.json), keyed by the binary's size and
// modification time: every process of one build reads what it would have
// computed itself, and a rebuild computes them anew. Written atomically,
// so two processes that miss at once both compute and either file stands.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace hst::testing_support {

// This binary's path and its build identity, "" when it cannot be read.
inline std::pair<std::string, std::string> this_binary() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  struct stat s {};
  if (error || ::stat(exe.c_str(), &s) != 0) return {"", ""};
  return {exe.string(), std::to_string(s.st_size) + ":" + std::to_string(s.st_mtim.tv_sec) + "." +
                            std::to_string(s.st_mtim.tv_nsec)};
}

// compute(), or what this build of the binary stored for `name`.
inline nlohmann::json cached(const std::string& name,
                             const std::function<nlohmann::json()>& compute) {
  const auto [exe, build] = this_binary();
  if (exe.empty()) return compute();
  const std::string file = exe + "." + name + ".json";
  try {
    const nlohmann::json stored = nlohmann::json::parse(std::ifstream(file));
    if (stored.at("build") == build) return stored.at("value");
  } catch (const std::exception&) {  // none yet, another build's, or torn: compute
  }
  const nlohmann::json value = compute();
  const std::string temporary = file + ".tmp." + std::to_string(::getpid());
  std::ofstream(temporary) << nlohmann::json{{"build", build}, {"value", value}};
  std::error_code ignored;
  std::filesystem::rename(temporary, file, ignored);
  return value;
}

// JSON keeps no NaN: null stands for it.
inline nlohmann::json number_json(double x) {
  return std::isnan(x) ? nlohmann::json() : nlohmann::json(x);
}
inline double json_number_or_nan(const nlohmann::json& j) {
  return j.is_null() ? std::nan("") : j.get<double>();
}

}  // namespace hst::testing_support
