// Fixed-size matrix types shared by the model's derivatives and the UKF:
// six variables are the four states and two inputs of one step, or the
// extended state of the estimator.
#pragma once

#include <Eigen/Core>

namespace hst {

template <typename T>
using Matrix46Of = Eigen::Matrix<T, 4, 6>;
template <typename T>
using Matrix6Of = Eigen::Matrix<T, 6, 6>;
using Matrix46 = Matrix46Of<double>;
using Matrix6 = Matrix6Of<double>;

}  // namespace hst
