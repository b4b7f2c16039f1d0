#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with AddressSanitizer and
# UndefinedBehaviorSanitizer) and runs each for a bounded time, as many at
# once as there are cores, on a corpus seeded with the shipped configs, the
# tests' fixtures and a results folder of a real run. Any crash, leak, uncaught exception or sanitizer report
# fails. FUZZ_SECONDS sets each target's time (default 60).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
bash scripts/setup.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

work=build/fuzz/work
rm -rf "$work"
mkdir -p "$work"/{instance,scenario,campaign,results}
cp configs/instances/*.yaml "$work/instance/"
cp configs/scenarios/*.yaml "$work/scenario/"
cp configs/*.yaml "$work/campaign/"

# A results folder of a real run (the release build's hstbench), as the
# results target reads it: its files joined by separator lines, ids renamed.
cmake --preset release >/dev/null
cmake --build --preset release --target hstbench >/dev/null
cat >"$work/tiny.yaml" <<YAML
campaign: fuzz_seed
seeds: [1]
scenarios:
  - file: $PWD/configs/scenarios/velocity_constant.yaml
    set: {duration_s: 0.5, settling_time_s: 0.2}
controllers:
  - {name: newton, solver: projected_newton}
open_loop:
  repeats: 1
  problem_sets:
    - {name: random, random: {count: 2, seed: 1}}
YAML
build/release/benchmarks/hstbench run "$work/tiny.yaml" -o "$work/folder" 2>/dev/null
first() { find "$1" -name "$2" | sort | head -1; }
{
  cat "$work/folder/manifest.json"; printf '\n#--8<--\n'
  sed -E 's/"cl-[0-9a-f]{12}"/"cl-fuzz"/' "$(first "$work/folder/runs" '*.json')"; printf '\n#--8<--\n'
  cat "$(first "$work/folder/runs" '*.csv')"; printf '\n#--8<--\n'
  sed -E 's/"ol-[0-9a-f]{12}"/"ol-fuzz"/' "$(first "$work/folder/open_loop" '*.json')"; printf '\n#--8<--\n'
  cat "$work/folder/open_loop_summary.csv"; printf '\n#--8<--\n'
  cat "$work/folder/performance_ratios.csv"
} >"$work/results/real_run"

# One target a core at a time: each libFuzzer process is single-threaded.
run_target() {
  local target=$1 binary="build/fuzz/fuzz/fuzz_${1}_file"
  [ "$target" = results ] && binary=build/fuzz/fuzz/fuzz_results_folder
  (cd "$work" && "$OLDPWD/$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
     -print_final_stats=1 "$target" >"$target.log" 2>&1)
}
report_target() {
  local target=$1 status=$2
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $target FAILED; the end of its log ($work/$target.log):"
    tail -40 "$work/$target.log"
  else
    echo "fuzz: $target for ${seconds} s: $(grep -E '^stat::number_of_executed_units|^stat::new_units_added' \
      "$work/$target.log" | tr '\n' ' ')"
  fi
}
targets=(instance scenario campaign results)
status=0
for ((first = 0; first < ${#targets[@]}; first += $(nproc))); do
  batch=("${targets[@]:first:$(nproc)}")
  declare -A pid=()
  for target in "${batch[@]}"; do
    run_target "$target" &
    pid[$target]=$!
  done
  for target in "${batch[@]}"; do
    target_status=0
    wait "${pid[$target]}" || target_status=$?
    report_target "$target" "$target_status"
    [ "$target_status" -eq 0 ] || status=1
  done
done
exit $status
