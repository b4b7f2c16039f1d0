// The shifted previous solution, the NMPC warm start, for both halves of
// U = [u_M,1..N, u_P,1..N] (eq. 14): the inputs of steps 2..N move forward
// one step, and the last place is filled by
// - kRepeatLast: the old u_N (the textbook shift), or
// - kDropLast: the old u_N-1, which then fills the last two places. The old
//   u_N acts on J only through the actuator lag of the final step, so the
//   optimiser can leave it poorly determined; moved to step N-1 it starts the
//   next solve far from its optimum. What it saves is measured in
//   docs/solvers.md ("Warm starts").
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "core/enum_names.hpp"

namespace hst {

enum class Shift { kRepeatLast, kDropLast };
inline constexpr EnumNames<Shift, 2> kShiftNames{
    {{Shift::kRepeatLast, "repeat_last"}, {Shift::kDropLast, "drop_last"}}};

// The shifted `u` into `to` (of u's size: no allocation), as shifted().
inline void shift_into(const Eigen::VectorXd& u, Shift shift, Eigen::VectorXd& to) {
  const Eigen::Index N = u.size() / 2;
  if (N < 2) {
    to = u;
    return;
  }
  const Eigen::Index last_kept = shift == Shift::kRepeatLast ? N - 1 : N - 2;
  for (Eigen::Index half = 0; half < 2; ++half) {
    for (Eigen::Index k = 0; k < N; ++k)
      to[half * N + k] = u[half * N + std::min(k + 1, last_kept)];
  }
}

inline Eigen::VectorXd shifted(const Eigen::VectorXd& u, Shift shift = Shift::kRepeatLast) {
  Eigen::VectorXd next(u.size());
  shift_into(u, shift, next);
  return next;
}

}  // namespace hst
