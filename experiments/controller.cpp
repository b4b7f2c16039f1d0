#include "experiments/controller.hpp"

#include <cmath>

namespace hst {

double Controller::deadline_s() const {
  return std::isfinite(budget.max_wall_time_s) ? budget.max_wall_time_s : ocp.sampling_time_s;
}

InitialGuess Controller::start() const {
  return std::visit([](const auto& options) { return options.initial_guess; }, solver);
}

std::optional<Eigen::VectorXd> Controller::guess_after(
    const std::optional<Eigen::VectorXd>& previous) const {
  if (!warm_start || !previous) return std::nullopt;
  return start() == InitialGuess::kPrevious ? *previous : shifted(*previous, shift);
}

}  // namespace hst
