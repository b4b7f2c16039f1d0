// The shifted previous solution, the usual NMPC warm start: the inputs of
// steps 2..N move forward one step and the last one is repeated, for both
// halves of U = [u_M,1..N, u_P,1..N] (eq. 14).
#pragma once

#include <Eigen/Core>

namespace hst {

inline Eigen::VectorXd shifted(const Eigen::VectorXd& u) {
  const Eigen::Index N = u.size() / 2;
  Eigen::VectorXd next(u.size());
  for (Eigen::Index half = 0; half < 2; ++half) {
    const auto from = u.segment(half * N, N);
    auto to = next.segment(half * N, N);
    to.head(N - 1) = from.tail(N - 1);
    to[N - 1] = from[N - 1];
  }
  return next;
}

}  // namespace hst
