#include "experiments/controller.hpp"

#include <cmath>

#include "solvers/registry.hpp"

namespace hst {

double Controller::deadline_s() const {
  return std::isfinite(budget.max_wall_time_s) ? budget.max_wall_time_s : ocp.sampling_time_s;
}

std::unique_ptr<Solver> Controller::make_solver() const {
  return hst::make_solver(solver, options, path, "solver");
}

}  // namespace hst
