// Units a user types that are not SI: inside, everything is SI.
#pragma once

#include <numbers>

namespace hst {

// Pump speeds are typed in rpm (`pump_speed_rpm`); inside, rad/s.
inline constexpr double kRpmToRadPerSecond = 2.0 * std::numbers::pi / 60.0;

}  // namespace hst
