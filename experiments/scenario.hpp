// A closed-loop scenario (paper V.A): what the plant is and does, everything
// except the controller. Reference, pump speed and load signals, the plant's
// parameter set and its uncertainty, the true disturbances of eq. 28, the
// integrator, the sensor and the estimator. Read from YAML; the format is in
// configs/README.md (read by config/scenario_file.hpp), and configs/scenarios/
// holds the paper's four.
#pragma once

#include <optional>
#include <string>

#include "core/cost.hpp"
#include "core/reference.hpp"
#include "core/ukf.hpp"
#include "experiments/tracking_loss.hpp"
#include "plant/cvode_plant.hpp"
#include "plant/parameter_uncertainty.hpp"

namespace hst {

struct Scenario {
  std::string name;
  Objective objective = Objective::kVelocity;
  // The weights every configuration's closed loop is judged by
  // (judging_cost); unset: the paper's of the objective.
  std::optional<CostWeights> judging_weights;
  Reference reference{0.0, {}};
  double duration_s = 60.0;
  double settling_time_s = 2.0;                     // summary errors also after this
  TrackingLossCriterion tracking_loss;              // a run that meets it is not ok
  HstParameters plant_parameters = rostock_like();  // after the uncertainty
  ParameterUncertainty uncertainty;
  PlantDisturbances disturbances;
  CvodeOptions integrator;
  State<double> plant_x0 = State<double>(1.0, 0.0, 0.0, 0.0);
  double sigma_dp_Pa = 3e4;  // sensor noise
  double sigma_omega_rad_s = 0.1;
  UkfOptions estimator;  // its noise levels default to the sensor's
  // The UKF's discretisation; unset: the controller's (one prediction model).
  std::optional<Discretisation> estimator_discretisation;
  ExtendedState<double> estimate_x0 = ExtendedState<double>::Zero();
};

// The closed-loop cost's stage cost (results/metrics.hpp): V of eq. 10 /
// 29-30 with the pressure rate in bar/s, the same for every configuration
// whatever its own cost; state terms only, so w_du is no part of it.
inline CostOptions judging_cost(const Scenario& s) {
  CostOptions c;
  c.objective = s.objective;
  c.weights = s.judging_weights.value_or(paper_simulation_weights(s.objective));
  c.weights.w_du_M = c.weights.w_du_P = 0.0;
  return c;
}

}  // namespace hst
