#!/usr/bin/env bash
# The main job: installs what is missing, builds the release preset, runs the
# default campaign (configs/default.yaml: the paper's four scenarios, the
# iteration budgets, Table I, the stiffness and robustness studies and an
# open-loop problem set) into output/default, solves its problem set on the
# bare-metal targets under QEMU (scripts/embedded.sh) and renders the report,
# output/default/report.html (and report.md, report.pdf). Rerun after an
# interruption, it resumes the campaign where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
# Only what the main job runs: hstbench and its libraries (scripts/test.sh
# builds the tests and benchmarks).
cmake --build --preset release --target hstbench
hstbench=./build/release/benchmarks/hstbench
# The campaign's processor-in-the-loop runs need the targets' controller firmware.
bash scripts/firmware.sh
# Exit 1 means every run was recorded and some did not end `ok` (a solver
# failure, a lost reference): the report is what shows them.
status=0
"$hstbench" run configs/default.yaml -j "$(nproc)" --resume || status=$?
if [ "$status" -gt 1 ]; then exit "$status"; fi
# The solvers on the Cortex-M4F and M7 under QEMU (the report's "Embedded
# targets"); a failed host check is recorded in the folder like a run not ok.
bash scripts/embedded.sh output/default || status=$(( $? > 1 ? $? : 1 ))
if [ "$status" -gt 1 ]; then exit "$status"; fi
"$hstbench" report output/default -o output/default/report.html --pdf
if [ "$status" -eq 1 ]; then
  echo "main: some runs did not end ok; the report's Failures section lists them"
fi
