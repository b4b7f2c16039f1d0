#include "experiments/tracking_loss.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments/closed_loop.hpp"

namespace hst {
namespace {

constexpr double kPascalPerBar = 1e5;

template <typename... Args>
std::string format(const char* pattern, Args... args) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, args...);
  return text;
}

}  // namespace

std::optional<TrackingLoss> find_tracking_loss(const std::vector<StepRecord>& steps,
                                               double settling_time_s,
                                               const TrackingLossCriterion& criterion,
                                               const std::string& unit) {
  if (steps.size() < 2) return std::nullopt;
  const double Ts = steps[1].t - steps[0].t;
  double scale = 0.0;
  for (const StepRecord& r : steps) scale = std::max(scale, std::abs(r.reference));
  const double threshold = criterion.error_fraction * scale;
  const auto window = static_cast<std::size_t>(std::max(1L, std::lround(criterion.window_s / Ts)));
  double sum_sq = 0.0;  // over the window: steps first .. k
  std::size_t first = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const StepRecord& r = steps[k];
    const double dp_bar = r.state[kPressure] / kPascalPerBar;
    if (criterion.max_pressure_bar > 0.0 && std::abs(dp_bar) > criterion.max_pressure_bar) {
      return TrackingLoss{r.t, format("the pressure reached %.4g bar at t = %.4g s, beyond the "
                                      "limit of +-%.4g bar",
                                      dp_bar, r.t, criterion.max_pressure_bar)};
    }
    if (criterion.error_fraction <= 0.0 || r.t < settling_time_s) {
      first = k + 1;
      continue;
    }
    const double e = r.reference - r.output;
    sum_sq += e * e;
    if (k + 1 - first > window) {
      const double old = steps[first].reference - steps[first].output;
      sum_sq = std::max(0.0, sum_sq - old * old);  // rounding must not make it negative
      ++first;
    }
    if (k + 1 - first < window) continue;
    const double rms = std::sqrt(sum_sq / static_cast<double>(window));
    if (rms > threshold) {
      return TrackingLoss{
          r.t, format("lost the reference at t = %.4g s: the RMS error over the last %.3g s, "
                      "%.3g %s, is above %.3g of the reference's largest magnitude (%.4g %s)",
                      r.t, criterion.window_s, rms, unit.c_str(), criterion.error_fraction, scale,
                      unit.c_str())};
    }
  }
  return std::nullopt;
}

}  // namespace hst
