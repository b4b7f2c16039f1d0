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

}  // namespace hst
