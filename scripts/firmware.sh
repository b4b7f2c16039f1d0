#!/usr/bin/env bash
# The bare-metal firmware of both targets (presets cortex-m4f, cortex-m7):
# the harness that solves problem sets (hst_target.elf) and the controller
# of processor-in-the-loop runs (hst_controller.elf), in build/TARGET/embedded.
set -euo pipefail
cd "$(dirname "$0")/.."
for target in cortex-m4f cortex-m7; do
  cmake --preset "$target" > /dev/null
  cmake --build --preset "$target" -j "$(nproc)"
done
