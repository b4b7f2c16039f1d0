// The solves a control step runs on a target: the solvers' kernels called
// directly, without Solver::solve's measurements and claim checks around
// them, under an iteration cap and a deadline on the caller's counter
// (TickDeadline). The start is resolved as Solver::solve resolves it. No
// allocation after construction.
#pragma once

#include <memory>

#include "solvers/control_kernel.hpp"
#include "solvers/coordinate_newton.hpp"
#include "solvers/projected_newton/minimiser.hpp"

namespace hst {

template <typename T>
class RealtimeSolver : public StepSolver<T> {
 public:
  void solve(const BasicOcp<T>& ocp, const Eigen::VectorXd* warm, SolveResult& result) final {
    if (warm) {
      request_.initial = *warm;
    } else {
      request_.initial.setZero();
    }
    if (warm || zero_start_ == ZeroStart::kProjected) {
      request_.initial = request_.initial.cwiseMax(ocp.lower_bounds().template cast<double>())
                             .cwiseMin(ocp.upper_bounds().template cast<double>());
    }
    request_.start = warm ? InitialGuess::kWarmStart : InitialGuess::kZeros;
    if (request_.ticks.now) request_.ticks.start = request_.ticks.now();
    if (request_.probe) request_.probe->restart();
    result.clear_counts();
    run(ocp, request_, result);
    point_ = result.u.template cast<T>();
    result.cost = static_cast<double>(ocp.cost(point_));  // the kernel's figure: what it minimised
  }

 protected:
  // `deadline`'s start is set at each solve; `probe`, when given, times
  // each solve's iterations.
  RealtimeSolver(int horizon, ZeroStart zero_start, int max_iterations, TickDeadline deadline,
                 IterationProbe* probe)
      : zero_start_(zero_start), point_(2 * horizon) {
    request_.initial = Eigen::VectorXd::Zero(2 * horizon);
    request_.max_iterations = max_iterations;
    request_.ticks = deadline;
    request_.probe = probe;
  }
  virtual void run(const BasicOcp<T>& ocp, const SolveRequest& request, SolveResult& result) = 0;

 private:
  ZeroStart zero_start_;
  SolveRequest request_;
  VectorOf<T> point_;
};

template <typename T, int kMax = projected_newton::kFixedCapacity>
class RealtimeProjectedNewton final : public RealtimeSolver<T> {
 public:
  RealtimeProjectedNewton(int horizon, const ProjectedNewtonOptions& options, int max_iterations,
                          TickDeadline deadline = {}, IterationProbe* probe = nullptr)
      : RealtimeSolver<T>(horizon, ZeroStart::kProjected, max_iterations, deadline, probe),
        minimiser_(horizon, options.step == NewtonStep::kRiccati, options) {}

 private:
  void run(const BasicOcp<T>& ocp, const SolveRequest& request, SolveResult& result) override {
    minimiser_.run(ocp, request, result);
  }
  projected_newton::Minimiser<T, kMax> minimiser_;
};

// The paper's method: the literal zero start (u_M = 0 until its first update).
template <typename T>
class RealtimeCoordinateNewton final : public RealtimeSolver<T> {
 public:
  RealtimeCoordinateNewton(int horizon, const CoordinateNewtonOptions& options,
                           IterationProbe* probe = nullptr)
      : RealtimeSolver<T>(horizon, ZeroStart::kLiteral, options.sweeps, {}, probe),
        options_(options),
        sweep_(sweep_for<T>(horizon, options)) {}

 private:
  void run(const BasicOcp<T>& ocp, const SolveRequest& request, SolveResult& result) override {
    run_sweeps(sweep_, ocp, options_, request, result);
  }
  CoordinateNewtonOptions options_;
  CoordinateSweep<T> sweep_;
};

}  // namespace hst
