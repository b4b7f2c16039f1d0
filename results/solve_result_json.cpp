#include "results/solve_result_json.hpp"

#include <cmath>
#include <vector>

namespace hst {
namespace {

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

nlohmann::ordered_json json_number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json to_json(const SolveResult& r) {
  const int N = static_cast<int>(r.u.size()) / 2;
  return {
      {"solver", r.solver},
      {"status", to_string(r.status)},
      {"success", is_success(r.status)},
      {"native_status", r.native_status},
      {"message", r.message},
      {"initial_guess", to_string(r.initial_guess)},
      {"u", to_vector(r.u)},
      {"u_M", to_vector(r.u.head(N))},
      {"u_P", to_vector(r.u.tail(N))},
      {"initial_cost", json_number(r.initial_cost)},
      {"cost", json_number(r.cost)},
      {"max_bound_violation", json_number(r.max_bound_violation)},
      {"projected_gradient_norm", json_number(r.projected_gradient_norm)},
      {"stationarity", json_number(r.stationarity)},
      {"verified_decrease", json_number(r.verified_decrease)},
      {"solve_time_s", r.solve_time_s},
      {"setup_time_s", r.setup_time_s},
      {"iterations", r.iterations},
      {"cost_evaluations", r.cost_evaluations},
      {"gradient_evaluations", r.gradient_evaluations},
      {"hessian_evaluations", r.hessian_evaluations},
      {"safeguarded_steps", r.safeguarded_steps},
  };
}

}  // namespace hst
