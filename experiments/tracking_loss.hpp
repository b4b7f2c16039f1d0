// When a closed-loop run has lost the reference: after the settling time, the
// RMS tracking error over a sliding window exceeds a fraction of the run's
// largest |reference|, or the pressure leaves a configured range. An
// oscillation the error crosses zero in (the rig with a stiffer, lighter
// plant than its model) is caught by the window's RMS where a test on |e| at
// each step is not. A run that finished but lost the reference is not `ok`
// (RunStatus::kLostReference); docs/results.md documents the criterion.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace hst {

struct StepRecord;  // experiments/closed_loop.hpp

struct TrackingLossCriterion {
  double error_fraction = 0.1;    // of the largest |reference|; 0: not checked
  double window_s = 1.0;          // of the sliding RMS
  double max_pressure_bar = 0.0;  // |dp| above it is a loss at any time; 0: not checked
};

struct TrackingLoss {
  double time_s;       // the end of the first window (or the step) that met the criterion
  std::string reason;  // in words, with the numbers
};

// `unit` names the tracked output's unit in the reason ("rad/s", "N m").
std::optional<TrackingLoss> find_tracking_loss(const std::vector<StepRecord>& steps,
                                               double settling_time_s,
                                               const TrackingLossCriterion& criterion,
                                               const std::string& unit);

}  // namespace hst
