#!/usr/bin/env bash
# Instructions per solve under valgrind's callgrind, against the committed
# baseline benchmarks/instruction_counts.json (benchmarks/instruction_counts.cpp).
#
#   bash scripts/instruction_counts.sh          count every case, compare
#   bash scripts/instruction_counts.sh --ci     the CI subset: exit 1 when a
#                                               count rose by more than 3 %
#   bash scripts/instruction_counts.sh --update count every case and write
#                                               the counts (a change meant
#                                               to be slower; commit the file)
#   ... --filter REGEX                          only the cases it matches
#
# Uses the release build (cmake --preset release && cmake --build --preset
# release); the counts belong to that build on this machine's Debian.
set -euo pipefail
cd "$(dirname "$0")/.."
baseline=benchmarks/instruction_counts.json
tool=build/release/benchmarks/hst_instruction_counts
mode=()
update=()
while [ $# -gt 0 ]; do
  case "$1" in
    --ci) mode+=(--ci) ;;
    --update) update=(--update) ;;
    --filter) mode+=(--filter "${2:?--filter needs a REGEX}"); shift ;;
    *) echo "usage: $0 [--ci | --update] [--filter REGEX]" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$tool" ] || { echo "$tool is missing: build the release preset first" >&2; exit 2; }
[ -f "$baseline" ] || "$tool" init "$baseline"
dumps=$(mktemp -d)
trap 'rm -rf "$dumps"' EXIT
valgrind --tool=callgrind --quiet --collect-atstart=no --toggle-collect='*::do_solve(*' \
  --callgrind-out-file="$dumps/callgrind.out" "$tool" measure "$baseline" "${mode[@]}" \
  --solves "$dumps/solves.json"
"$tool" compare "$baseline" "$dumps" "${mode[@]}" "${update[@]}" --solves "$dumps/solves.json"
