// A small campaign for the loader and runner tests: two short scenarios
// (one a shipped file cut to one second), two fast controllers, a random
// open-loop problem set.
#pragma once

#include <string>

namespace hst::testing_support {

inline std::string small_campaign(const std::string& output, const std::string& extra = "") {
  return "campaign: small\n"
         "output: " +
         output +
         "\n"
         "seeds: [1, 2]\n"
         "scenarios:\n"
         "  - file: " HST_SOURCE_DIR
         "/configs/scenarios/velocity_constant.yaml\n"
         "    set: {duration_s: 0.5, settling_time_s: 0.2}\n"
         "  - name: torque_short\n"
         "    objective: torque\n"
         "    duration_s: 0.5\n"
         "    settling_time_s: 0.2\n"
         "    reference: {initial: 10}\n"
         "    plant: {x0: {alpha_M: 1.0, alpha_P: 0.4, dp_Pa: 1.4e6, omega_M_rad_s: 29.0}}\n"
         "controllers:\n"
         "  - name: newton\n"
         "    solver: projected_newton\n"
         "  - name: paper\n"
         "    solver: coordinate_newton\n"
         "    options: {sweeps: 10}\n"
         "    warm_start: false\n"
         "experiments:\n"
         "  - name: main\n"
         "  - name: horizons\n"
         "    scenarios: [velocity_constant]\n"
         "    controllers: [newton]\n"
         "    seeds: [1]\n"
         "    sweep: {horizon: [3, 10]}\n"
         "open_loop:\n"
         "  repeats: 2\n"
         "  problem_sets:\n"
         "    - name: random\n"
         "      random: {count: 3, seed: 5}\n" +
         extra;
}

// The small campaign with one more experiment after its own two.
inline std::string small_campaign_with(const std::string& output, const std::string& experiment) {
  std::string text = small_campaign(output);
  return text.insert(text.find("open_loop:"), experiment);
}

// An experiment whose heun variant repeats the main experiment's newton run
// of seed 1 (heun is the default, rostock_like the set it restates); its rk4
// variant is a run of its own.
inline constexpr const char* kRepeatingExperiment =
    "  - name: again\n    scenarios: [velocity_constant]\n    controllers: [newton]\n"
    "    seeds: [1]\n    sweep:\n      discretisation: [heun, rk4]\n"
    "      parameter_set: [rostock_like]\n";

// The smallest campaign that runs: one short scenario, one fast controller,
// one closed-loop run per seed (three seeds: three shards of one run each).
inline std::string tiny_campaign(const std::string& output) {
  return "campaign: tiny\n"
         "output: " +
         output +
         "\n"
         "seeds: [1, 2, 3]\n"
         "scenarios:\n"
         "  - file: " HST_SOURCE_DIR
         "/configs/scenarios/velocity_constant.yaml\n"
         "    set: {duration_s: 0.3, settling_time_s: 0.1}\n"
         "controllers:\n"
         "  - name: newton\n"
         "    solver: projected_newton\n";
}

}  // namespace hst::testing_support
