#!/usr/bin/env bash
# The solvers on the bare-metal targets: builds the harness with the
# cortex-m4f and cortex-m7 presets and runs `hstbench embedded` on both
# (QEMU mps2-an386 and mps2-an500), writing RESULTS/embedded/TARGET.csv and
# .json. On the M4F it first checks that no single-precision solve can
# reach soft-float double arithmetic (scripts/soft_float_calls.sh). Needs
# a results folder with problem sets and the release build of hstbench.
#
#   bash scripts/embedded.sh [RESULTS]          default output/default
#   bash scripts/embedded.sh --ci               a small harvested set, 3 instances,
#                                               and the processor-in-the-loop test
set -euo pipefail
cd "$(dirname "$0")/.."
hstbench=./build/release/benchmarks/hstbench
[ -x "$hstbench" ] || { echo "$hstbench is missing: build the release preset first" >&2; exit 2; }
limit=()
results=${1:-output/default}
if [ "${1:-}" = "--ci" ]; then
  # The default campaign's problem sets alone (harvest and reference solves).
  results=$(mktemp -d)
  trap 'rm -rf "$results"' EXIT
  "$hstbench" run configs/default.yaml -o "$results/set" --problem-sets-only -j "$(nproc)"
  results="$results/set"
  limit=(--limit 3)
fi
bash scripts/firmware.sh
for target in cortex-m4f cortex-m7; do
  elf="build/$target/embedded/hst_target.elf"
  arm-none-eabi-size "$elf"
  if [ "$target" = cortex-m4f ]; then
    # No double arithmetic in the float solves (the FPU has none); the same
    # check must find the double solve's, or it sees nothing.
    bash scripts/soft_float_calls.sh "$elf"
    if bash scripts/soft_float_calls.sh "$elf" 'solve_projected_newton<double>' > /dev/null; then
      echo "soft_float_calls.sh finds no soft-float call in the double solve: it cannot see" >&2
      exit 1
    fi
  fi
  "$hstbench" embedded "$results" --target "$target" "${limit[@]}"
done
if [ "${1:-}" = "--ci" ]; then
  # Processor in the loop on both targets, beside the host's runs.
  HST_FIRMWARE_ROOT=build ./build/release/tests/test_pil
fi
