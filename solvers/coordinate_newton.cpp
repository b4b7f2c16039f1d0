#include "solvers/coordinate_newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace hst {
namespace {

// The predicted trajectory and running cost for the current inputs. A change
// of the input at step k leaves x_0 .. x_k-1 and the first k-1 stage costs as
// they were, so only steps k..N are simulated again: this is what makes a
// central-difference sweep cheaper than 3 x 2N full horizon simulations.
class Rollout {
 public:
  Rollout(const Ocp& ocp, const Eigen::VectorXd& u)
      : ocp_(ocp), u_(u), N_(ocp.horizon()), x_(N_ + 1), prefix_cost_(N_ + 1) {
    x_[0] = ocp.definition().x0;
    prefix_cost_[0] = 0.0;
    recompute_from(1);
  }

  double cost() const { return prefix_cost_[N_]; }

  // Steps k..N again after u_M,k or u_P,k changed.
  void recompute_from(int k) {
    for (int i = k; i <= N_; ++i) {
      x_[i] = ocp_.step(x_[i - 1], u_[i - 1], u_[N_ + i - 1]);
      prefix_cost_[i] = prefix_cost_[i - 1] + ocp_.stage_cost(x_[i], i);
    }
  }

  // J with element j of U set to `value`, the others as they are.
  double cost_with(int j, double value) const {
    const int k = j < N_ ? j + 1 : j - N_ + 1;
    const double u_M = j < N_ ? value : u_[k - 1];
    const double u_P = j < N_ ? u_[N_ + k - 1] : value;
    State<double> x = ocp_.step(x_[k - 1], u_M, u_P);
    double J = prefix_cost_[k - 1] + ocp_.stage_cost(x, k);
    for (int i = k + 1; i <= N_; ++i) {
      x = ocp_.step(x, u_[i - 1], u_[N_ + i - 1]);
      J += ocp_.stage_cost(x, i);
    }
    return J;
  }

  static int step_of(int j, int N) { return j < N ? j + 1 : j - N + 1; }

 private:
  const Ocp& ocp_;
  const Eigen::VectorXd& u_;  // the solver's iterate, read where it lives
  int N_;
  std::vector<State<double>> x_;
  std::vector<double> prefix_cost_;
};

}  // namespace

CoordinateNewton::CoordinateNewton(CoordinateNewtonOptions options)
    : Solver("coordinate_newton"), options_(options) {}

void CoordinateNewton::do_solve(const Ocp& ocp, const Eigen::VectorXd* warm_start,
                                const SolveBudget& budget, SolveResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const int N = ocp.horizon();
  const int n = ocp.num_variables();
  const Eigen::VectorXd& lower = ocp.lower_bounds();
  const Eigen::VectorXd& upper = ocp.upper_bounds();
  const bool warm = options_.initial_guess == InitialGuess::kWarmStart && warm_start != nullptr;
  Eigen::VectorXd& u = result.u;
  u = warm ? ocp.project(*warm_start) : Eigen::VectorXd::Zero(n);
  result.initial_guess = warm ? "warm_start" : "zeros";

  Rollout rollout(ocp, u);
  result.cost_evaluations = 1;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  const double du = options_.perturbation;
  const int sweeps = std::min(options_.sweeps, budget.max_iterations);
  result.status = SolveStatus::kCompleted;

  for (int sweep = 0; sweep < sweeps; ++sweep) {
    double largest_move = 0.0;
    for (int j = 0; j < n; ++j) {
      const double J0 = rollout.cost();
      double g = 0.0;
      double h = 0.0;
      if (options_.derivatives == DerivativeSource::kCentralDifference) {
        const double J_plus = rollout.cost_with(j, u[j] + du);
        const double J_minus = rollout.cost_with(j, u[j] - du);
        result.cost_evaluations += 2;
        g = (J_plus - J_minus) / (2.0 * du);            // eq. 15
        h = (J_plus - 2.0 * J0 + J_minus) / (du * du);  // eq. 15
      } else {
        ocp.cost_gradient_hessian(u, gradient, hessian);
        ++result.gradient_evaluations;
        ++result.hessian_evaluations;
        g = gradient[j];
        h = hessian(j, j);
      }

      double next = u[j];
      if (!std::isfinite(g) || !std::isfinite(h)) {
        ++result.safeguarded_steps;
      } else if (h > 0.0) {
        next = std::clamp(u[j] - g / h, lower[j], upper[j]);  // eq. 16
      } else {
        ++result.safeguarded_steps;
        if (g != 0.0) {
          const double bound = g > 0.0 ? lower[j] : upper[j];
          ++result.cost_evaluations;
          if (rollout.cost_with(j, bound) < J0) next = bound;
        }
      }
      // The paper's zero start leaves u_M below its bound until updated.
      next = std::clamp(next, lower[j], upper[j]);
      if (next != u[j]) {
        largest_move = std::max(largest_move, std::abs(next - u[j]));
        u[j] = next;
        rollout.recompute_from(Rollout::step_of(j, N));
        ++result.cost_evaluations;
      }
    }
    ++result.iterations;
    if (options_.step_tolerance > 0.0 && largest_move <= options_.step_tolerance) {
      result.status = SolveStatus::kConverged;
      break;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > budget.max_wall_time_s && sweep + 1 < options_.sweeps) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
  }
  if (result.status == SolveStatus::kCompleted && sweeps < options_.sweeps) {
    result.status = SolveStatus::kIterationLimit;
  }
  result.message = std::string(to_string(result.status)) + " after " +
                   std::to_string(result.iterations) + " sweeps";
}

std::unique_ptr<Solver> make_coordinate_newton(YamlMap& options) {
  CoordinateNewtonOptions o;
  o.sweeps = options.get_int("sweeps", o.sweeps);
  if (o.sweeps < 1) options.fail("sweeps", "must be at least 1");
  o.perturbation = options.get_double("perturbation", o.perturbation);
  if (o.perturbation <= 0.0) options.fail("perturbation", "must be positive");
  o.derivatives = options.get_enum("derivatives", kDerivativeSourceNames, o.derivatives);
  o.initial_guess = options.get_enum("initial_guess", kInitialGuessNames, o.initial_guess);
  o.step_tolerance = options.get_double("step_tolerance", o.step_tolerance);
  if (o.step_tolerance < 0.0) options.fail("step_tolerance", "must not be negative");
  return std::make_unique<CoordinateNewton>(o);
}

}  // namespace hst
