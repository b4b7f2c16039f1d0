// An instance record's problem, as the target reads it (instance_blob.hpp).
#pragma once

#include "core/ocp.hpp"
#include "embedded/instance_blob.hpp"

namespace hst::embedded {

inline OcpDefinition definition_of(const InstanceRecord& r) {
  OcpDefinition d;
  int i = 0;
  for_each_parameter(d.parameters, [&](const char*, double& value) { value = r.parameters[i++]; });
  d.cost.objective = static_cast<Objective>(r.objective);
  d.cost.pressure_term = static_cast<PressureTerm>(r.pressure_term);
  d.cost.pressure_unit = static_cast<PressureUnit>(r.pressure_unit);
  d.cost.weights = {r.weights[0], r.weights[1], r.weights[2], r.weights[3],
                    r.weights[4], r.weights[5], r.weights[6]};
  d.discretisation = static_cast<Discretisation>(r.discretisation);
  d.horizon = static_cast<int>(r.horizon);
  d.sampling_time_s = r.sampling_time_s;
  d.exogenous = {r.omega_P, r.q_U, r.tau_U};
  d.x0 = State<double>(r.x0[0], r.x0[1], r.x0[2], r.x0[3]);
  d.previous_input = Input<double>(r.previous_input[0], r.previous_input[1]);
  d.reference = Eigen::Map<const Eigen::VectorXd>(r.reference, d.horizon);
  return d;
}

}  // namespace hst::embedded
