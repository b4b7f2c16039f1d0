#!/usr/bin/env bash
# The solvers on the bare-metal targets: builds the harness with the
# cortex-m4f and cortex-m7 presets and runs `hstbench embedded` on both
# (QEMU mps2-an386 and mps2-an500), writing RESULTS/embedded/TARGET.csv and
# .json. Needs a results folder with problem sets and the release build of
# hstbench.
#
#   bash scripts/embedded.sh [RESULTS]          default output/default
#   bash scripts/embedded.sh --ci               a small harvested set, 3 instances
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
for target in cortex-m4f cortex-m7; do
  cmake --preset "$target" > /dev/null
  cmake --build --preset "$target" -j "$(nproc)"
  arm-none-eabi-size "build/$target/embedded/hst_target.elf"
  "$hstbench" embedded "$results" --target "$target" "${limit[@]}"
done
