#include "benchmarks/result_json.hpp"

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
      {"initial_guess", r.initial_guess},
      {"u", to_vector(r.u)},
      {"u_M", to_vector(r.u.head(N))},
      {"u_P", to_vector(r.u.tail(N))},
      {"cost", json_number(r.cost)},
      {"max_bound_violation", json_number(r.max_bound_violation)},
      {"projected_gradient_norm", json_number(r.projected_gradient_norm)},
      {"solve_time_s", r.solve_time_s},
      {"setup_time_s", r.setup_time_s},
      {"iterations", r.iterations},
      {"cost_evaluations", r.cost_evaluations},
      {"gradient_evaluations", r.gradient_evaluations},
      {"hessian_evaluations", r.hessian_evaluations},
      {"safeguarded_steps", r.safeguarded_steps},
  };
}

nlohmann::ordered_json describe(const OcpDefinition& d) {
  nlohmann::ordered_json parameters = {{"set", d.parameters.name}};
  for_each_parameter(d.parameters, [&](const char* key, double value) { parameters[key] = value; });
  const CostWeights& w = d.cost.weights;
  return {
      {"parameters", parameters},
      {"objective", to_string(d.cost.objective)},
      {"cost",
       {{"weights", {{"w1", w.w1}, {"w2", w.w2}, {"w3", w.w3}, {"w4", w.w4}, {"p", w.p}}},
        {"pressure_term", to_string(d.cost.pressure_term)},
        {"pressure_unit", to_string(d.cost.pressure_unit)}}},
      {"horizon", d.horizon},
      {"sampling_time_s", d.sampling_time_s},
      {"discretisation", to_string(d.discretisation)},
      {"pump_speed_rad_s", d.exogenous.omega_P},
      {"disturbances", {{"q_U_m3_s", d.exogenous.q_U}, {"tau_U_Nm", d.exogenous.tau_U}}},
      {"x0",
       {{"alpha_M", d.x0[kAlphaM]},
        {"alpha_P", d.x0[kAlphaP]},
        {"dp_Pa", d.x0[kPressure]},
        {"omega_M_rad_s", d.x0[kOmegaM]}}},
      {"reference", to_vector(d.reference)},
  };
}

nlohmann::ordered_json to_instance_json(const OcpDefinition& definition,
                                        const std::optional<Eigen::VectorXd>& initial_guess) {
  nlohmann::ordered_json instance = describe(definition);
  instance["parameters"]["set"] = "rostock_like";  // the base every set derives from
  if (initial_guess) instance["initial_guess"] = to_vector(*initial_guess);
  return instance;
}

}  // namespace hst
