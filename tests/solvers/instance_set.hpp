// The fixed set of OCP instances every solver is checked on, with the best
// known solution as reference (experiments/best_known.hpp), and for Ipopt
// and projected_newton, which that search uses, a multi-start of the other
// alone: both objectives, the three discretisations, N in
// {3, 5, 10}, at closed-loop-like operating points (most optima have some
// inputs on a bound), plus instances with a weak motor-angle weight whose
// optima are interior, and instances with the input-rate term on.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"
#include "experiments/best_known.hpp"
#include "solvers/ipopt_solver.hpp"
#include "solvers/projected_newton/projected_newton.hpp"

namespace hst::testing_support {

struct ReferencedInstance {
  std::string name;
  std::shared_ptr<const Ocp> ocp;
  SolveResult reference;  // the best known solution (experiments/best_known.hpp)
  int active_bounds;      // at the reference
};

inline constexpr int kRandomStarts = 4;

// The lowest verified cost of `solver` from zeros and from random points.
inline double multi_start(Solver& solver, const Ocp& ocp, std::mt19937& rng) {
  double best = std::nan("");
  const auto consider = [&](const SolveResult& r) {
    if (r.status == SolveStatus::kConverged && !(r.cost >= best)) best = r.cost;
  };
  consider(solver.solve(ocp));
  for (int start = 0; start < kRandomStarts; ++start) {
    Eigen::VectorXd u(ocp.num_variables());
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      u[i] = between(rng, ocp.lower_bounds()[i], ocp.upper_bounds()[i]);
    }
    consider(solver.solve(ocp, u));
  }
  return best;
}

inline int count_active_bounds(const Ocp& ocp, const Eigen::VectorXd& u) {
  int active = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double gap = std::min(u[i] - ocp.lower_bounds()[i], ocp.upper_bounds()[i] - u[i]);
    if (gap < 1e-7) ++active;
  }
  return active;
}

inline const std::vector<ReferencedInstance>& instance_set() {
  static const std::vector<ReferencedInstance> set = [] {
    std::vector<ReferencedInstance> out;
    std::mt19937 rng(20240521);
    BestKnownSearch best_known;
    const auto add = [&](const std::string& name, const OcpDefinition& d) {
      auto ocp = std::make_shared<const Ocp>(d);
      const BestKnown best = best_known.find(*ocp);
      SolveResult r = best.result.value_or(SolveResult{});  // a failure the set's test reports
      const int active = count_active_bounds(*ocp, r.u);
      out.push_back({name, std::move(ocp), std::move(r), active});
    };
    for (Objective o : {Objective::kVelocity, Objective::kTorque}) {
      for (Discretisation d :
           {Discretisation::kEuler, Discretisation::kHeun, Discretisation::kRk4}) {
        for (int N : {3, 5, 10}) {
          for (int i = 0; i < 3; ++i) {
            add(std::string(to_string(o)) + "_" + std::string(to_string(d)) + "_N" +
                    std::to_string(N) + "_" + std::to_string(i),
                operating_point_definition(rng, o, d, N));
          }
        }
      }
    }
    // The input-rate term on (core/cost.hpp), weighted like the tracking
    // term and from a previous input drawn in the box.
    for (Objective o : {Objective::kVelocity, Objective::kTorque}) {
      for (int N : {5, 10}) {
        for (int i = 0; i < 2; ++i) {
          OcpDefinition d = operating_point_definition(rng, o, Discretisation::kHeun, N);
          d.cost.weights.w_du_M = between(rng, 0.1, 10.0) * d.cost.weights.w1;
          d.cost.weights.w_du_P = between(rng, 0.1, 10.0) * d.cost.weights.w1;
          d.previous_input << between(rng, d.parameters.eps_M, 1.0), between(rng, -1.0, 1.0);
          add("input_rate_" + std::string(to_string(o)) + "_N" + std::to_string(N) + "_" +
                  std::to_string(i),
              d);
        }
      }
    }
    // Interior optima: drawn until the optimum has no input on a bound
    // (screened with projected_newton, which is fast and agrees with Ipopt).
    const auto screen = make_solver("projected_newton", YAML::Node());
    int interior = 0;
    for (int attempt = 0; attempt < 2000 && interior < 6; ++attempt) {
      const Objective o = attempt % 2 ? Objective::kTorque : Objective::kVelocity;
      OcpDefinition d =
          operating_point_definition(rng, o, Discretisation::kHeun, 3 + 2 * (attempt % 2));
      d.cost.weights.w3 *= 1e-3;
      const Ocp ocp(d);
      if (count_active_bounds(ocp, screen->solve(ocp).u) > 0) continue;
      add("interior_" + std::string(to_string(o)) + "_" + std::to_string(interior++), d);
    }
    return out;
  }();
  return set;
}

// One method alone on every instance of the set, from zeros and
// kRandomStarts points drawn in the box: the reference for the other method,
// so that neither checks itself. Built on first use, so that only the tests
// of those two back ends pay for the multi-starts.
// multi_start of `solver` on every instance of the set, in its order.
inline std::vector<double> multi_start_costs(Solver& solver) {
  std::mt19937 starts(7);
  std::vector<double> out;
  for (const ReferencedInstance& i : instance_set()) {
    out.push_back(multi_start(solver, *i.ocp, starts));
  }
  return out;
}

inline const std::vector<double>& ipopt_only_costs() {
  static const std::vector<double> costs = [] {
    IpoptSolver ipopt({.tolerance = 1e-10, .max_iterations = 3000});
    return multi_start_costs(ipopt);
  }();
  return costs;
}

inline const std::vector<double>& newton_only_costs() {
  static const std::vector<double> costs = [] {
    ProjectedNewton newton({});
    return multi_start_costs(newton);
  }();
  return costs;
}

}  // namespace hst::testing_support
