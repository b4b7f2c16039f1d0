// A file in a fresh temporary folder, removed with it.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace hst::testing_support {

class TempDir {
 public:
  TempDir() {
    std::random_device seed;
    path_ = std::filesystem::temp_directory_path() /
            ("hstbench-test-" + std::to_string(seed()) + std::to_string(seed()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file) << text;
    return file.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// A valid velocity instance; tests replace or append lines to break it.
inline const char* kValidInstance = R"(parameters: rostock_like
objective: velocity
horizon: 3
sampling_time_s: 0.05
discretisation: heun
pump_speed_rpm: 700
x0: {alpha_M: 1.0, alpha_P: 0.5, dp_Pa: 1.5e6, omega_M_rad_s: 40.0}
disturbances: {q_U_m3_s: 1.5e-6, tau_U_Nm: 7.0}
reference: [41, 42, 43]
)";

}  // namespace hst::testing_support
