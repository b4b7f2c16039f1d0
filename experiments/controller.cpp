#include "experiments/controller.hpp"

#include <cmath>

namespace hst {

double Controller::deadline_s() const {
  return std::isfinite(budget.max_wall_time_s) ? budget.max_wall_time_s : ocp.sampling_time_s;
}

}  // namespace hst
