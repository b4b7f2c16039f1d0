// Forward-over-forward automatic differentiation with Eigen's AutoDiffScalar:
// one evaluation of a function of n variables gives its value, gradient and
// Hessian. Used on small pieces (one discretisation step, one stage cost),
// never on the whole horizon.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace hst {

template <int n>
using Dual1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, n, 1>>;
template <int n>
using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<Dual1<n>, n, 1>>;

// Variables z_0 .. z_n-1 seeded for first and second derivatives.
template <int n>
Eigen::Matrix<Dual2<n>, n, 1> seed_second_order(const Eigen::Matrix<double, n, 1>& z) {
  Eigen::Matrix<Dual2<n>, n, 1> out;
  for (int i = 0; i < n; ++i) {
    out[i].value() = Dual1<n>(z[i], n, i);
    out[i].derivatives().setConstant(Dual1<n>(0.0));
    out[i].derivatives()[i] = Dual1<n>(1.0);
  }
  return out;
}

template <int n>
Eigen::Matrix<Dual1<n>, n, 1> seed_first_order(const Eigen::Matrix<double, n, 1>& z) {
  Eigen::Matrix<Dual1<n>, n, 1> out;
  for (int i = 0; i < n; ++i) out[i] = Dual1<n>(z[i], n, i);
  return out;
}

template <int n>
Eigen::Matrix<double, n, 1> gradient_of(const Dual2<n>& v) {
  return v.value().derivatives();
}

template <int n>
Eigen::Matrix<double, n, n> hessian_of(const Dual2<n>& v) {
  Eigen::Matrix<double, n, n> h;
  for (int i = 0; i < n; ++i) h.row(i) = v.derivatives()[i].derivatives().transpose();
  return h;
}

}  // namespace hst
