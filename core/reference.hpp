// Reference signals for the closed loop: holds joined by smooth cosine ramps
// (docs/parameters.md: velocity between about 30 and 130 rad/s, torque between
// about 8 and 12 N m), r(t) continuous with a continuous slope.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace hst {

class Reference {
 public:
  struct Segment {
    double duration_s;  // ramp to `value` over this time (0: a jump)
    double value;
  };

  // Starts at `initial`, then each segment ramps to its value; after the
  // last segment the value holds. A hold is a segment to the same value.
  Reference(double initial, std::vector<Segment> segments)
      : initial_(initial), segments_(std::move(segments)) {
    for (const Segment& s : segments_) {
      if (!(s.duration_s >= 0.0) || !std::isfinite(s.value)) {
        throw std::invalid_argument("reference: segment durations must be >= 0, values finite");
      }
    }
  }

  double at(double t) const {
    double start = 0.0;
    double from = initial_;
    for (const Segment& s : segments_) {
      if (t < start + s.duration_s) {
        const double phase = (t - start) / s.duration_s;  // in [0, 1)
        return from + (s.value - from) * 0.5 * (1.0 - std::cos(std::numbers::pi * phase));
      }
      start += s.duration_s;
      from = s.value;
    }
    return from;
  }

  double duration_s() const {
    double total = 0.0;
    for (const Segment& s : segments_) total += s.duration_s;
    return total;
  }

 private:
  double initial_;
  std::vector<Segment> segments_;
};

}  // namespace hst
