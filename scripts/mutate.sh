#!/usr/bin/env bash
# Mutation check (not in CI): applies deliberate bugs one at a time to the
# sources, rebuilds the release preset and runs the test suite, which must
# fail on each. Every mutant is an exact text edit that must match once: a
# mutant that no longer applies is an error, never a survivor by accident.
# The files are restored from a copy (not from git, so uncommitted work is
# safe) and the build is brought back at the end. Prints one line per
# mutant and exits 1 when one survives. `mutate.sh WORD` runs only the
# mutants whose name holds WORD. A test that runs past 120 s counts
# as failed (a mutant can make a solver grind to its iteration limit).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release >/dev/null

backup=$(mktemp -d /tmp/hstbench-mutate.XXXXXX)
current=""
restore() {
  if [ -n "$current" ] && [ -f "$backup/file" ]; then cp "$backup/file" "$current"; fi
  current=""
}
trap 'restore; rm -rf "$backup"' EXIT

# name | file | text | replacement
mutants=(
  "gradient sign flipped|core/ocp.cpp|gradient[k - 1] = step.jacobian.col(4).dot(step.adjoint);|gradient[k - 1] = -step.jacobian.col(4).dot(step.adjoint);"
  "bound projection dropped|core/ocp.cpp|return u.cwiseMax(lower_).cwiseMin(upper_);|return Eigen::VectorXd(u);"
  "verification skipped|solvers/solver.cpp|if (!check.verified()) {|if (false && !check.verified()) {"
  "warm start shifted the wrong way|core/shift.hpp|to[k] = from[std::min(k + 1, last_kept)];|to[k] = from[std::min(k > 0 ? k - 1 : k, last_kept)];"
  "u_M and u_P swapped in the CSV|results/run_records.cpp|r.input[kUM], r.input[kUP]}|r.input[kUP], r.input[kUM]}"
  "merge accepts a missing shard|results/merge.cpp|if (!outcome.missing.empty()) {|if (false && !outcome.missing.empty()) {"
  "input-rate gradient misses the earlier input|core/ocp.cpp|if (k > 1) gradient[a * N + k - 2] -= 2.0 * w * increment;|"
  "Riccati stages drop the input-rate coupling|solvers/projected_newton/stage_form.hpp|stage.model(4 + a, 6 + a) -= curvature;|"
  "arc search accepts any step|solvers/projected_newton/arc_search.hpp|if (J - cost_ >= armijo_ * g.dot(u - trial_) - noise) return true;|if (true || J - cost_ >= armijo_ * g.dot(u - trial_) - noise) return true;"
  "active set never releases a bound|solvers/projected_newton/active_set_step.hpp|face_.held[release] = 0;|break;"
  "factored Gauss-Newton stages drop G_k from Q|solvers/projected_newton/stage_form.hpp|const StateMatrix PG = P + cost_hessian(stage);|const StateMatrix PG = P;"
  "bordered solve skips the correction|solvers/projected_newton/face_border.hpp|x.noalias() -= columns_.leftCols(size_) * lambda;|"
  "hybrid Hessian never switches|solvers/projected_newton/hessian_schedule.hpp|const bool slow = local && step_size > kSlowContraction * previous_local_step_;|const bool slow = false;"
  "input-rate stages drop P's input block|solvers/projected_newton/stage_form.hpp|P.template bottomRightCorner<2, 2>();|Eigen::Matrix2d::Zero();"
  "Holm does not adjust|results/statistics.hpp|const double scaled = static_cast<double>(p.size() - rank) * p[order[rank]];|const double scaled = p[order[rank]];"
  "equivalence ignores the margin|results/verdict.hpp|p_equivalent.push_back(stats::p_below(x.difference, margin));|p_equivalent.push_back(stats::p_below(x.difference, 1e300));"
  "meets on the mean, not the bound|results/verdict.hpp|v.evidence == Evidence::kStatistical ? error.upper(v.rules.alpha) : error.mean;|error.mean;"
  "the closed-loop cost drops the motor term|results/metrics.cpp|c.total = c.terms[0] + c.terms[1] + c.terms[2] + c.terms[3];|c.total = c.terms[0] + c.terms[1] + c.terms[3];"
  "J* never starts from zeros|experiments/step_optimum.cpp|if (starts.zeros) consider(newton_.solve(ocp));|"
  "formulation finding across OCPs|results/verdict.hpp|const Ranked* optimum = optimum_of.at(r.formulation);|const Ranked* optimum = optimum_of.begin()->second;"
)

only="${1:-}"
survivors=0 tried=0
for entry in "${mutants[@]}"; do
  IFS='|' read -r name file text replacement <<<"$entry"
  [[ -z "$only" || "$name" == *"$only"* ]] || continue
  tried=$((tried + 1))
  current=$file
  cp "$file" "$backup/file"
  python3 - "$file" "$text" "$replacement" <<'PY'
import sys
path, text, replacement = sys.argv[1:4]
source = open(path).read()
if source.count(text) != 1:
    sys.exit(f"mutate: '{text}' occurs {source.count(text)} times in {path}, expected once")
open(path, "w").write(source.replace(text, replacement))
PY
  if ! cmake --build --preset release >"$backup/build.log" 2>&1; then
    echo "mutant '$name': killed by the compiler"
  elif ctest --preset release -j2 --stop-on-failure --timeout 120 >"$backup/test.log" 2>&1; then
    echo "mutant '$name': SURVIVED (the suite passed)"
    survivors=$((survivors + 1))
  else
    failed=$(grep -m1 -E '\*\*\*Failed|\*\*\*Timeout|\*\*\*Exception|SEGFAULT' "$backup/test.log" |
             sed -E 's/.*Test +#[0-9]+: //; s/ \.\.\..*//')
    echo "mutant '$name': killed (first failing test: ${failed:-see ctest})"
  fi
  restore
done
cmake --build --preset release >/dev/null
echo "mutate: $((tried - survivors)) of $tried mutants killed"
[ "$tried" -gt 0 ] && [ "$survivors" -eq 0 ]
