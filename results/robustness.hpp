// Statistics across plant draws and seeds (docs/results.md, "Robustness"):
// per experiment, scenario and configuration (the controller with its sweep
// values, the draw left out), the RMS error after settling (mean, median,
// p95, worst), the failure rate (runs not `ok`, a lost reference included)
// and the deadline-miss rate (runs with a solve slower than its deadline);
// the error's statistics with seeded bootstrap 95 % intervals, the rates
// with Clopper-Pearson ones (results/statistics.hpp); paired comparisons of
// two configurations on the same plants and seeds; and the rank correlation of
// the error with each drawn plant parameter (plant over model).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "results/records.hpp"

namespace hst {

// From the closed-loop run records (runs/cl-*.json), in any order. Groups of
// one run have no spread and are left out.
record::Robustness robustness_tables(const std::vector<nlohmann::ordered_json>& runs);

// The bootstrap's resamples and seed: fixed, so the intervals are reproducible.
inline constexpr int kBootstrapResamples = 2000;
inline constexpr unsigned kBootstrapSeed = 1;

}  // namespace hst
