// A campaign file (configs/README.md): parameter sets, scenarios, controllers,
// experiments (scenarios x controllers x sweeps x seeds) and open-loop
// problem sets, expanded into runs with stable ids. Everything is parsed and
// every solver is built at load time, so a bad campaign fails before the
// first run, with the YAML path and line of the mistake.
#pragma once

#include <cstddef>
#include <string>

#include "experiments/runs.hpp"

namespace hst {

// A campaign's runs are held in memory (a few kB each) and listed in its
// manifest; draws and sweeps multiply, and a typo must not fill the memory.
inline constexpr std::size_t kMaxClosedLoopRuns = 100000;

// Throws ConfigError naming the file, the YAML path and the line; also when
// the campaign expands to more than `max_closed_loop_runs` runs (the fuzzer
// sets a lower limit, so that one input stays within its time limit).
Campaign load_campaign(const std::string& filename,
                       std::size_t max_closed_loop_runs = kMaxClosedLoopRuns);

}  // namespace hst
