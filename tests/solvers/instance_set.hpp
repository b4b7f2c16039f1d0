// The fixed set of OCP instances every solver is checked on, with the best
// known solution as reference (experiments/best_known.hpp), and for Ipopt
// and projected_newton, which that search uses, a multi-start of the other
// alone: both objectives, the three discretisations, N in
// {3, 5, 10}, at closed-loop-like operating points (most optima have some
// inputs on a bound), plus instances with a weak motor-angle weight whose
// optima are interior, and instances with the input-rate term on.
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"
#include "experiments/best_known.hpp"
#include "reference_cache.hpp"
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

using NamedDefinitions = std::vector<std::pair<std::string, OcpDefinition>>;

// The set's definitions, drawn in a fixed order; of the candidates for an
// interior optimum, those `interior` accepts (by their attempt number).
inline NamedDefinitions draw_definitions(
    const std::function<bool(int attempt, const OcpDefinition&)>& interior) {
  NamedDefinitions out;
  std::mt19937 rng(20240521);
  for (Objective o : {Objective::kVelocity, Objective::kTorque}) {
    for (Discretisation d : {Discretisation::kEuler, Discretisation::kHeun, Discretisation::kRk4}) {
      for (int N : {3, 5, 10}) {
        for (int i = 0; i < 3; ++i) {
          out.emplace_back(std::string(to_string(o)) + "_" + std::string(to_string(d)) + "_N" +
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
        out.emplace_back("input_rate_" + std::string(to_string(o)) + "_N" + std::to_string(N) +
                             "_" + std::to_string(i),
                         d);
      }
    }
  }
  // Interior optima: a weak motor-angle weight, drawn until six optima have
  // no input on a bound.
  int accepted = 0;
  for (int attempt = 0; attempt < 2000 && accepted < 6; ++attempt) {
    const Objective o = attempt % 2 ? Objective::kTorque : Objective::kVelocity;
    OcpDefinition d =
        operating_point_definition(rng, o, Discretisation::kHeun, 3 + 2 * (attempt % 2));
    d.cost.weights.w3 *= 1e-3;
    if (!interior(attempt, d)) continue;
    out.emplace_back("interior_" + std::string(to_string(o)) + "_" + std::to_string(accepted++), d);
  }
  return out;
}

// What the set costs to build: the interior screening (with
// projected_newton, which is fast and agrees with Ipopt) and each
// instance's best known solution.
inline nlohmann::json compute_instance_set() {
  const auto screen = make_solver("projected_newton", YAML::Node());
  nlohmann::json attempts = nlohmann::json::array(), references = nlohmann::json::array();
  const NamedDefinitions definitions = draw_definitions([&](int attempt, const OcpDefinition& d) {
    const Ocp ocp(d);
    const bool interior = count_active_bounds(ocp, screen->solve(ocp).u) == 0;
    if (interior) attempts.push_back(attempt);
    return interior;
  });
  BestKnownSearch best_known;
  for (const auto& [name, d] : definitions) {
    // A failure (no verified candidate) the set's test reports.
    const SolveResult r = best_known.find(Ocp(d)).result.value_or(SolveResult{});
    references.push_back({{"cost", number_json(r.cost)},
                          {"status", static_cast<int>(r.status)},
                          {"u", std::vector<double>(r.u.data(), r.u.data() + r.u.size())}});
  }
  return {{"interior_attempts", attempts}, {"references", references}};
}

inline const std::vector<ReferencedInstance>& instance_set() {
  static const std::vector<ReferencedInstance> set = [] {
    const nlohmann::json stored = cached("instance_set", compute_instance_set);
    const std::vector<int> accepted = stored.at("interior_attempts").get<std::vector<int>>();
    const NamedDefinitions definitions = draw_definitions([&](int attempt, const OcpDefinition&) {
      return std::find(accepted.begin(), accepted.end(), attempt) != accepted.end();
    });
    std::vector<ReferencedInstance> out;
    for (std::size_t i = 0; i < definitions.size(); ++i) {
      const nlohmann::json& ref = stored.at("references").at(i);
      auto ocp = std::make_shared<const Ocp>(definitions[i].second);
      SolveResult r;
      r.cost = json_number_or_nan(ref.at("cost"));
      r.status = static_cast<SolveStatus>(ref.at("status").get<int>());
      const std::vector<double> u = ref.at("u").get<std::vector<double>>();
      r.u = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
      const int active = count_active_bounds(*ocp, r.u);
      out.push_back({definitions[i].first, std::move(ocp), std::move(r), active});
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

// A list of costs through the cache (NaN where no start converged).
inline std::vector<double> cached_costs(const std::string& name,
                                        const std::function<std::vector<double>()>& compute) {
  const nlohmann::json stored = cached(name, [&] {
    nlohmann::json out = nlohmann::json::array();
    for (double cost : compute()) out.push_back(number_json(cost));
    return out;
  });
  std::vector<double> costs;
  for (const nlohmann::json& cost : stored) costs.push_back(json_number_or_nan(cost));
  return costs;
}

inline const std::vector<double>& ipopt_only_costs() {
  static const std::vector<double> costs = cached_costs("ipopt_only_costs", [] {
    IpoptSolver ipopt({.tolerance = 1e-10, .max_iterations = 3000});
    return multi_start_costs(ipopt);
  });
  return costs;
}

inline const std::vector<double>& newton_only_costs() {
  static const std::vector<double> costs = cached_costs("newton_only_costs", [] {
    ProjectedNewton newton({});
    return multi_start_costs(newton);
  });
  return costs;
}

}  // namespace hst::testing_support
