#!/usr/bin/env bash
# Harvests the worst-case problem sets again (benchmarks/problem_sets/harvest.yaml)
# and writes each under its set's name beside the campaign: harvested_N5.json,
# harvested_N40.json, harvested_N160.json. 16 minutes on 2 cores here, most
# of it Ipopt's best known costs at N = 160. The instruction-count baseline
# counts these files: after a harvest, run scripts/instruction_counts.sh --update.
set -euo pipefail
cd "$(dirname "$0")/.."
tool=build/release/benchmarks/hstbench
[ -x "$tool" ] || { echo "$tool is missing: build the release preset first" >&2; exit 2; }
output=$(mktemp -d)
trap 'rm -rf "$output"' EXIT
"$tool" run benchmarks/problem_sets/harvest.yaml -o "$output" -j 2
for file in "$output"/problem_sets/ps-*.json; do
  name=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["problem_set"]["name"])' "$file")
  cp "$file" "benchmarks/problem_sets/$name.json"
  echo "harvest: benchmarks/problem_sets/$name.json"
done
