// The fixed set of OCP instances every solver is checked on, with a tight
// Ipopt reference: both objectives, the three discretisations, N in
// {3, 5, 10}, at closed-loop-like operating points (most optima have some
// inputs on a bound), plus instances with a weak motor-angle weight whose
// optima are interior.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "../core/random_instances.hpp"
#include "config/solver_options_file.hpp"

namespace hst::testing_support {

struct ReferencedInstance {
  std::string name;
  std::shared_ptr<const Ocp> ocp;
  SolveResult reference;  // the best verified result of Ipopt at tol 1e-10 and projected_newton
  int active_bounds;      // at the reference
};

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
    const auto ipopt = make_solver("ipopt", YAML::Load("{tolerance: 1e-10}"));
    const auto newton = make_solver("projected_newton", YAML::Node());
    // Ipopt's interior points can stop a little above a bound-active optimum
    // (its claim then fails the framework's check): projected_newton, from
    // Ipopt's point and from zeros, gives the other candidates.
    const auto best_verified = [&](const Ocp& ocp) {
      SolveResult best = ipopt->solve(ocp);
      for (const SolveResult& r : {newton->solve(ocp, best.u), newton->solve(ocp)}) {
        const bool better = r.status == SolveStatus::kConverged &&
                            (best.status != SolveStatus::kConverged || r.cost < best.cost);
        if (better) best = r;
      }
      return best;
    };
    const auto add = [&](const std::string& name, const OcpDefinition& d) {
      auto ocp = std::make_shared<const Ocp>(d);
      SolveResult r = best_verified(*ocp);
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

}  // namespace hst::testing_support
