// projected_newton: a projected Newton method for the box-constrained OCP.
//
// Beyond the paper (Bertsekas, "Projected Newton methods for optimization
// problems with simple constraints", SIAM J. Control Optim. 20(2), 1982),
// behind the Solver interface. The folder holds its parts, as Ceres splits
// its solver:
// - minimiser.hpp: the iteration, its stopping tests, the search phase and
//   the Hessian schedule (search_phase.hpp, hessian_schedule.hpp);
// - evaluator.hpp: the Ocp's values and derivatives;
// - face_solver.hpp: the Newton step on one face, by DenseFaceSolver or
//   RiccatiFaceSolver (stage_form.hpp, face_border.hpp);
// - active_set_step.hpp: the step over the box; arc_search.hpp: the search
//   along its projection arc.
// None of them does I/O or knows the registry. Each is a template on the
// real type T, double or float (`precision: single`, precision.hpp).
#pragma once

#include <memory>

#include "solvers/projected_newton/options.hpp"
#include "solvers/solver.hpp"

namespace hst {

class ProjectedNewton final : public Solver {
 public:
  explicit ProjectedNewton(const ProjectedNewtonOptions& options);
  ~ProjectedNewton() override;
  const ProjectedNewtonOptions& options() const { return options_; }

 protected:
  void do_solve(const Ocp& ocp, const SolveRequest& request, SolveResult& result) override;

 private:
  ProjectedNewtonOptions options_;
  struct Storage;  // iteration storage, reused while the horizon stays the same
  std::unique_ptr<Storage> storage_;
};

// The decrease of J, relative to |J(u)|, that at most kNewtonCheckIterations
// projected Newton iterations in double find from u (the default options;
// the exact Hessian where the weights are no sum of squares): the
// framework's second test of a convergence claim (Solver::verify_claim). The
// gradient and Newton arcs of the first test (convergence_check.hpp) miss
// the decrease along the epsilon-active face of an ill-conditioned problem,
// where a float answer stops at long horizons; these iterations find it. At
// a true optimum the first one stops on its model. 0 where they find none.
inline constexpr int kNewtonCheckIterations = 50;
double newton_iterations_decrease(const Ocp& ocp, const Eigen::VectorXd& u, double cost);

// Both tests of a claim at u, with J's gradient and cost there: the arcs
// (verify_stationarity), then, where they find no decrease beyond
// `threshold`, newton_iterations_decrease. For Solver::verify_claim and the
// host's check of target answers alike.
struct ClaimCheck {
  double relative_decrease = 0;  // the larger of the two tests'; infinite: not finite at u
  bool by_newton = false;        // the arcs found none, the Newton iterations ran
};
ClaimCheck check_claim(const Ocp& ocp, const Eigen::VectorXd& u, const Eigen::VectorXd& gradient,
                       double cost, double threshold);

}  // namespace hst
