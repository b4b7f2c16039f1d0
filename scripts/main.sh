#!/usr/bin/env bash
# The main job: installs what is missing, builds the release preset and
# solves the shipped example instance with the paper's solver. (Campaigns and
# reports replace this once they exist.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
./build/release/benchmarks/hstbench solve configs/instances/velocity_step.yaml
