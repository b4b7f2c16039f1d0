#include "solvers/convergence_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hst {

template <typename T>
T stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u, const VectorOf<T>& gradient, T cost) {
  const T scale = cost_scale(cost);
  T largest = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const T step =
        std::clamp(u[i] - gradient[i] / scale, ocp.lower_bounds()[i], ocp.upper_bounds()[i]) - u[i];
    largest = std::max(largest, std::abs(step));
  }
  return largest;
}

template <typename T>
BasicVerificationResult<T> verify_stationarity(const BasicOcp<T>& ocp, const VectorOf<T>& u,
                                               const VectorOf<T>& gradient, T cost, T threshold) {
  StationarityCheck<T> check(ocp.horizon());
  return {check.verify(ocp, u, gradient, cost, threshold), check.best_point()};
}

template double stationarity(const Ocp&, const VectorOf<double>&, const VectorOf<double>&, double);
template float stationarity(const BasicOcp<float>&, const VectorOf<float>&, const VectorOf<float>&,
                            float);
template VerificationResult verify_stationarity(const Ocp&, const VectorOf<double>&,
                                                const VectorOf<double>&, double, double);
template BasicVerificationResult<float> verify_stationarity(const BasicOcp<float>&,
                                                            const VectorOf<float>&,
                                                            const VectorOf<float>&, float, float);

}  // namespace hst
