#include "results/provenance.hpp"

#include <ceres/version.h>
#include <coin/IpoptConfig.h>
#include <sundials/sundials_config.h>
#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <nlopt.hpp>
#include <string>
#include <thread>

#include "generated/git_commit.hpp"  // at every build, by cmake/write_git_commit.cmake
#include "results/record_json.hpp"
#include "results/records.hpp"

namespace hst {
namespace {

using Json = nlohmann::ordered_json;

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

}  // namespace

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

record::BuildProvenance this_build() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return {.git_commit = HST_GIT_COMMIT,
          .build_type = HST_BUILD_TYPE,
          .compiler = __VERSION__,
          .versions = {.ipopt = IPOPT_VERSION,
                       .nlopt = std::to_string(major) + "." + std::to_string(minor) + "." +
                                std::to_string(bugfix),
                       .sundials = SUNDIALS_VERSION,
                       .ceres = CERES_VERSION_STRING,
                       .eigen = std::to_string(EIGEN_WORLD_VERSION) + "." +
                                std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                std::to_string(EIGEN_MINOR_VERSION)}};
}

Json build_provenance() { return record::to_json(this_build()); }

Json provenance() {
  double load[3] = {0.0, 0.0, 0.0};
  const int loads = getloadavg(load, 3);
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  record::Provenance p;
  p.build = this_build();
  p.machine = {.host = host,
               .cpu_model = cpu_model(),
               .cores = static_cast<int>(std::thread::hardware_concurrency()),
               .load_average_1min = loads > 0 ? load[0] : std::nan("")};
  p.date = utc_now();
  return record::to_json(p);
}

bool same_build(const Json& a, const Json& b) {
  if (!a.is_object() || !b.is_object()) return false;
  for (const std::string& key : record::field_names<record::BuildProvenance>()) {
    if (!a.contains(key) || !b.contains(key) || a[key] != b[key]) return false;
  }
  return true;
}

}  // namespace hst
