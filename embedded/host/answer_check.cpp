#include "embedded/host/answer_check.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "solvers/convergence_check.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst::embedded {
namespace {

// Double answers equal the host build's J to this relative difference.
constexpr double kHostEqual = 1e-9;
// Except the paper's method's: newlib and glibc round sin and tan apart in
// the last bit, and eq. 15's second difference multiplies that by J / du^2
// (1e8 J at du = 1e-4) at every element of ten sweeps that do not converge;
// in float, du is 1.5e-2 and the rounding 2^29 times coarser. Measured on
// the default campaign's harvested set: up to 3.6e-7 (M7) and 6.7e-4.
constexpr double kSweepsEqual[2] = {1e-6, 1e-2};  // double, single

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

// A relative difference in words: "3.2e-10 |J|".
std::string relative(double difference) {
  std::ostringstream out;
  out.precision(2);
  out << difference << " |J|";
  return out.str();
}

// projected_newton's double answers against the host build's J, its float
// ones by the double verification of their claim; the paper's method
// (which claims nothing) against the host's sweeps in the same precision.
}  // namespace

CheckedAnswer check_answer(const Ocp& ocp, const ProblemInstance& instance, const AnswerRecord& a,
                           double per_tick) {
  CheckedAnswer c;
  c.answer = a;
  c.instructions = a.ticks * per_tick;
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
  } else if (static_cast<TargetSolver>(a.solver) == TargetSolver::kCoordinateNewton) {
    c.passed = difference <= kSweepsEqual[a.single != 0.0] && status == host.status;
    c.detail = "J differs from the host's sweeps by " + relative(difference);
  } else if (a.single == 0.0) {
    c.passed = difference <= kHostEqual && status == host.status;
    c.detail = "J differs from the host's by " + relative(difference);
  } else {
    const double threshold = verified_decrease_threshold(Precision::kSingle, kVerifiedDecrease);
    const VerificationResult v = verify_stationarity(ocp, u, g, c.cost, threshold);
    c.passed = status == SolveStatus::kConverged && v.verified();
    c.detail = "verified decrease " + relative(v.relative_decrease);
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
          .sampling_time_s = instance.definition.sampling_time_s,
          .cost = c.cost,
          .host_cost = c.host_cost,
          .check = c.passed ? "ok" : "failed",
          .detail = c.detail};
}

}  // namespace hst::embedded
