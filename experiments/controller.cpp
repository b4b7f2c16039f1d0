#include "experiments/controller.hpp"

#include <cmath>

namespace hst {

double Controller::deadline_s() const {
  return std::isfinite(budget.max_wall_time_s) ? budget.max_wall_time_s : ocp.sampling_time_s;
}

InitialGuess Controller::start() const {
  return std::visit([](const auto& options) { return options.initial_guess; }, solver);
}

Precision Controller::precision() const {
  return std::visit(
      [](const auto& options) {
        if constexpr (requires { options.precision; }) return options.precision;
        return Precision::kDouble;
      },
      solver);
}

WarmStart Controller::warm_start_rule() const {
  return {.enabled = warm_start, .shifted = start() != InitialGuess::kPrevious, .shift = shift};
}

}  // namespace hst
