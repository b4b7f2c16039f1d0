#include "experiments/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "experiments/tracking_loss.hpp"

namespace hst {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double tracked_output(const CostOptions& cost, const ModelCoefficients& plant,
                      const State<double>& x) {
  return cost.objective == Objective::kVelocity
             ? x[kOmegaM]
             : hydraulic_torque(plant, x, displacements(plant, x));
}

// The framework's solve inside the control kernel: claims checked, times
// measured, every step's problem and start shown to the hooks.
class MeasuredSolve final : public StepSolver<double> {
 public:
  MeasuredSolve(Solver& solver, const SolveBudget& budget, const ClosedLoopHooks& hooks)
      : solver_(solver), budget_(budget), hooks_(hooks) {}

  void solve(const Ocp& ocp, const Eigen::VectorXd* warm, SolveResult& result) override {
    guess_.reset();
    if (warm) guess_ = *warm;
    if (hooks_.on_ocp) hooks_.on_ocp(step_, ocp, guess_);
    result = solver_.solve(ocp, guess_, budget_);
    ++step_;
  }
  const std::optional<Eigen::VectorXd>& last_guess() const { return guess_; }

 private:
  Solver& solver_;
  SolveBudget budget_;
  const ClosedLoopHooks& hooks_;
  std::optional<Eigen::VectorXd> guess_;
  int step_ = 0;
};

// The controller on the host: the control kernel around the framework's solve.
class HostController final : public LoopController {
 public:
  HostController(const Scenario& scenario, const Controller& controller, Solver& solver,
                 const ClosedLoopHooks& hooks)
      : measured_(solver, controller.budget, hooks),
        kernel_(controller.ocp,
                Ukf(controller.ocp.parameters, estimator_options(scenario, controller),
                    controller.ocp.sampling_time_s, scenario.estimate_x0),
                controller.warm_start_rule(), measured_) {}

  bool step(int, const Eigen::Vector2d* y, double omega_P, const Eigen::VectorXd& window) override {
    const auto start = Clock::now();
    if (y) kernel_.correct(*y);
    counts_.estimator_time_s = y ? seconds_since(start) : 0.0;
    return kernel_.control(omega_P, window.data());
  }
  const ExtendedState<double>& estimate() const override { return kernel_.estimate(); }
  const Input<double>& input() const override { return kernel_.input(); }
  const SolveResult& solved() const override { return kernel_.solved(); }
  const Ocp& problem() const override { return kernel_.problem(); }
  const std::optional<Eigen::VectorXd>& start() const override { return measured_.last_guess(); }
  const StepCounts& counts() const override { return counts_; }

 private:
  MeasuredSolve measured_;
  ControlKernel<double> kernel_;
  StepCounts counts_;
};

// Counts a failed solve (the first one's reason kept) and an unusable point.
void book_solve(int k, const SolveResult& solved, ClosedLoopResult& result) {
  if (!is_success(solved.status) && result.solver_failures++ == 0) {
    result.first_failure = "step " + std::to_string(k) + ": " +
                           std::string(to_string(solved.status)) + ": " + solved.message;
  }
  if (!solved.has_usable_point()) ++result.unusable_solutions;
}

// What step k records before the plant moves: the true state and
// disturbances beside the estimate, the input and the solve.
StepRecord step_record(const Scenario& scenario, const Controller& controller,
                       const CvodePlant& plant, double t, const ExtendedState<double>& estimate,
                       const Input<double>& held, const Ocp& ocp, const SolveResult& solved,
                       const StepOptimum& optimum) {
  const PlantDisturbances& disturbances = scenario.disturbances;
  const State<double> x = plant.state();
  const PlantModel& model = plant.model();
  const double acceleration = model.rhs(t, x, held)[kOmegaM];
  return StepRecord{
      .t = t,
      .reference = scenario.reference.at(t),
      .pump_speed_rad_s = disturbances.pump_speed_rad_s.at(t),
      .load_torque_Nm = disturbances.load_torque_Nm.at(t),
      .output = tracked_output(controller.ocp.cost, model.coefficients(), x),
      .state = x,
      .estimate = estimate,
      .true_leakage = disturbances.leakage_per_pascal * x[kPressure],
      .true_torque_disturbance =
          disturbances.inertial_fraction * scenario.plant_parameters.J_V * acceleration +
          model.static_torque(x[kOmegaM], t),
      .measurement = Eigen::Vector2d::Zero(),
      .input = held,
      .solve_status = solved.status,
      .iterations = solved.iterations,
      .cost = solved.cost,
      .solve_time_s = solved.solve_time_s,
      .solve_cpu_time_s = solved.solve_cpu_time_s,
      .plant_time_s = 0.0,
      .estimator_time_s = 0.0,
      .stability_criterion = solved.has_usable_point()
                                 ? ocp.stability_criterion(solved.u, scenario.reference.at(t))
                                 : std::nan(""),
      .optimal_cost = optimum.cost,
      .suboptimality = optimum.suboptimality,
  };
}

// A run that ended ok has lost the reference if its tracking says so.
void judge_tracking(const Scenario& scenario, ClosedLoopResult& result) {
  if (result.status != RunStatus::kOk) return;  // a run cut short already says why
  const std::optional<TrackingLoss> loss =
      find_tracking_loss(result.steps, scenario.settling_time_s, scenario.tracking_loss,
                         scenario.objective == Objective::kVelocity ? "rad/s" : "N m");
  if (!loss) return;
  result.status = RunStatus::kLostReference;
  result.message = loss->reason;
  result.lost_reference_at_s = loss->time_s;
}

}  // namespace

UkfOptions estimator_options(const Scenario& scenario, const Controller& controller) {
  UkfOptions estimator = scenario.estimator;
  estimator.discretisation =
      scenario.estimator_discretisation.value_or(controller.ocp.discretisation);
  return estimator;
}

ClosedLoopResult run_closed_loop(const Scenario& scenario, const Controller& controller,
                                 unsigned seed, Solver& solver, const ClosedLoopHooks& hooks) {
  HostController host(scenario, controller, solver, hooks);
  return run_closed_loop(scenario, controller, seed, host, hooks);
}

ClosedLoopResult run_closed_loop(const Scenario& scenario, const Controller& controller,
                                 unsigned seed, LoopController& side,
                                 const ClosedLoopHooks& hooks) {
  ClosedLoopResult result;
  const double Ts = controller.ocp.sampling_time_s;
  const int N = controller.ocp.horizon;
  CvodePlant plant(scenario.plant_parameters, scenario.disturbances, scenario.integrator,
                   scenario.plant_x0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit_noise(0.0, 1.0);
  std::optional<Eigen::Vector2d> measured_y;  // at the end of the last interval
  Eigen::VectorXd window(N);
  StepOptimumSearch optimum_search;  // outside the timed solve

  const int steps = static_cast<int>(std::lround(scenario.duration_s / Ts));
  result.steps.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    if (hooks.stop && hooks.stop->load()) {
      result.status = RunStatus::kCancelled;
      result.message = "stopped after " + std::to_string(k) + " steps";
      break;
    }
    const double t = k * Ts;
    const double pump_speed = scenario.disturbances.pump_speed_rad_s.at(t);
    for (int i = 0; i < N; ++i) window[i] = scenario.reference.at(t + (i + 1) * Ts);
    if (!side.step(k, measured_y ? &*measured_y : nullptr, pump_speed, window)) {
      result.status = RunStatus::kEstimatorFailure;
      result.message = "the UKF estimate is not finite";
      break;
    }
    const SolveResult& solved = side.solved();
    const StepOptimum optimum =
        optimum_search.find(side.problem(), solved, side.start(), StepOptimumSearch::starts_at(k));
    book_solve(k, solved, result);
    StepRecord record = step_record(scenario, controller, plant, t, side.estimate(), side.input(),
                                    side.problem(), solved, optimum);
    record.estimator_time_s = side.counts().estimator_time_s;
    record.step_instructions = side.counts().step_instructions;
    record.solve_instructions = side.counts().solve_instructions;
    record.longest_iteration_instructions = side.counts().longest_iteration_instructions;
    record.fixed_instructions = side.counts().fixed_instructions;

    const auto plant_start = Clock::now();
    const PlantStatus plant_status = plant.advance(side.input(), Ts);
    record.plant_time_s = seconds_since(plant_start);
    if (plant_status != PlantStatus::kOk) {
      result.steps.push_back(record);
      result.status = run_status(plant.status());
      result.message = plant.message();
      break;
    }
    const State<double>& next = plant.state();
    measured_y = Eigen::Vector2d(next[kPressure] + scenario.sigma_dp_Pa * unit_noise(rng),
                                 next[kOmegaM] + scenario.sigma_omega_rad_s * unit_noise(rng));
    record.measurement = *measured_y;
    result.steps.push_back(record);
  }
  judge_tracking(scenario, result);
  return result;
}

}  // namespace hst
