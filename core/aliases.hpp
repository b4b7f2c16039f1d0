// Fixed-size matrix types shared by the model's derivatives and the UKF:
// six variables are the four states and two inputs of one step, or the
// extended state of the estimator.
#pragma once

#include <Eigen/Core>

namespace hst {

using Matrix46 = Eigen::Matrix<double, 4, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

}  // namespace hst
