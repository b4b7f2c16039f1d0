#include "embedded/host/answer_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "solvers/convergence_check.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst::embedded {
namespace {

// projected_newton's double answers equal the host build's J to this
// relative difference.
constexpr double kHostEqual = 1e-9;
// The paper's method's do not: newlib and glibc round sin and tan apart in
// the last bit, and eq. 15's second difference multiplies that by J / du^2
// at every element of ten sweeps that do not converge. Its answers are held
// to this many times the instance's own last-bit spread (last_bit_spread).
// Measured on the default campaign's harvested set (92 instances, warm and
// cold, both precisions, both targets, 2026-12-23): the target's difference
// from the host's sweeps was at most 4.7 times the spread (up to 7.6e-3 |J|
// in single, 4.5e-7 in double, where the spread was 3.2e-4 and 1.2e-8 at
// the median).
constexpr double kSpreads = 10.0;
// A spread below this many epsilons of the precision counts as that many.
constexpr double kSpreadFloorUlps = 64.0;

SolveResult host_solve(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a) {
  const bool single = a.single != 0.0, warm = a.warm != 0.0;
  const Precision precision = single ? Precision::kSingle : Precision::kDouble;
  std::optional<Eigen::VectorXd> guess;
  if (warm) guess = instance.warm_start.value_or(Eigen::VectorXd::Zero(ocp.num_variables()));
  if (static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton) {
    CoordinateNewton sweeps(
        {.sweeps = 10,
         .initial_guess = warm ? InitialGuess::kWarmStart : InitialGuess::kZeros,
         .precision = precision});
    return sweeps.solve(ocp, guess);
  }
  ProjectedNewton newton({.precision = precision});
  return newton.solve(ocp, guess);
}

// Two significant digits: "3.2e-10".
std::string two_digits(double value) {
  std::ostringstream out;
  out.precision(2);
  out << value;
  return out.str();
}

// A relative difference in words: "3.2e-10 |J|".
std::string relative(double difference) { return two_digits(difference) + " |J|"; }

// How far the host's sweeps move J when the instance differs in the last
// bit of the sweeps' precision (each component of x0 nudged by one
// epsilon in turn): the sensitivity that newlib's and glibc's last-bit
// differences in sin and tan act through.
double last_bit_spread(const ProblemInstance& instance, const AnswerRecord& a, double host_cost) {
  const double eps = a.single != 0.0 ? double(std::numeric_limits<float>::epsilon())
                                     : std::numeric_limits<double>::epsilon();
  double spread = kSpreadFloorUlps * eps;
  for (int k = 0; k < 4; ++k) {
    OcpDefinition d = instance.definition;
    d.x0[k] += std::abs(d.x0[k]) > 0.0 ? std::abs(d.x0[k]) * eps : eps;
    const double cost = host_solve(Ocp(d), instance, a).cost;
    spread = std::max(spread, std::abs(cost - host_cost) / std::abs(host_cost));
  }
  return spread;
}

}  // namespace

// projected_newton's double answers against the host build's J, its float
// ones by the double verification of their claim; the paper's method
// (which claims nothing) against the host's sweeps in the same precision.
CheckedAnswer check_answer(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a,
                           double per_tick) {
  CheckedAnswer c;
  c.answer = a;
  c.instructions = a.ticks * per_tick;
  c.deadline_instructions = a.deadline_ticks * per_tick;
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(a.u, ocp.num_variables());
  const SolveResult host = host_solve(ocp, instance, a);
  c.host_cost = host.cost;
  Eigen::VectorXd g;
  c.cost = ocp.cost_gradient(u, g);
  const double difference = std::abs(c.cost - c.host_cost) / std::abs(c.host_cost);
  const auto status = static_cast<SolveStatus>(a.status);
  if (!u.allFinite() || !std::isfinite(c.cost) || ocp.max_bound_violation(u) > 0.0) {
    c.detail = "not a finite point in the box";
  } else if (a.mallocs > 0.0) {
    c.detail = "the solve called malloc";
  } else if (a.deadline_ticks > 0.0) {
    // Stopped by its deadline: after it, with the status that says so.
    c.passed = status == SolveStatus::kTimeLimit && a.ticks > a.deadline_ticks;
    c.detail = std::string(c.passed ? "stopped" : "not stopped") + " by its deadline of " +
               two_digits(c.deadline_instructions) + " instructions, after " +
               two_digits(c.instructions) + " and " + two_digits(a.iterations) + " iterations";
  } else if (static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton) {
    const double spread = last_bit_spread(instance, a, c.host_cost);
    c.passed = difference <= kSpreads * spread && status == host.status;
    c.detail = "J differs from the host's sweeps by " + relative(difference) + ", " +
               two_digits(difference / spread) + " times the last-bit spread " + relative(spread);
  } else if (a.single == 0.0) {
    c.passed = difference <= kHostEqual && status == host.status;
    c.detail = "J differs from the host's by " + relative(difference);
  } else {
    const double threshold = verified_decrease_threshold(Precision::kSingle, kVerifiedDecrease);
    // The framework's two tests, as Solver::verify_claim runs them.
    const double decrease = check_claim(ocp, u, g, c.cost, threshold).relative_decrease;
    c.passed = status == SolveStatus::kConverged && decrease <= threshold;
    c.detail = "verified decrease " + relative(decrease);
  }
  return c;
}

record::EmbeddedAnswer answer_row(const CheckedAnswer& c, const ProblemInstance& instance) {
  const AnswerRecord& a = c.answer;
  return {.instance = static_cast<int>(a.instance),
          .source = instance.source,
          .solver = a.solver == 0.0 ? "coordinate_newton" : "projected_newton",
          .precision = a.single != 0.0 ? "single" : "double",
          .start = a.warm != 0.0 ? "warm" : "cold",
          .status = std::string(to_string(static_cast<SolveStatus>(a.status))),
          .iterations = a.iterations,
          .instructions = c.instructions,
          .mallocs = a.mallocs,
          .deadline_instructions = c.deadline_instructions,
          .sampling_time_s = instance.definition.sampling_time_s,
          .cost = c.cost,
          .host_cost = c.host_cost,
          .check = c.passed ? "ok" : "failed",
          .detail = c.detail};
}

}  // namespace hst::embedded
