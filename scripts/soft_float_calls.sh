#!/usr/bin/env bash
# Soft-float double arithmetic reachable from the single-precision solves
# of the Cortex-M4F firmware, whose FPU has no double: every __aeabi_d*
# helper call on any path, not only the paths a test set happens to take.
# Disassembles the ELF and follows each direct call and tail call (bl,
# b.w) from the roots; the float face solvers' virtual methods and the
# sweeps' std::function bodies, reached through blx, are roots of their
# own. Prints the call chain to each helper; exits 1 when there is one.
#
# The interface is in double (SolveRequest, SolveResult): the functions
# that take the start and give the answer may round the one to float and
# widen the other to double (__aeabi_d2f, __aeabi_f2d, 2N each a solve).
# Those calls are counted apart; any other is a failure.
#
#   bash scripts/soft_float_calls.sh ELF [ROOTS]
#
# ROOTS is an extended regular expression on demangled function names
# (default: the harness's single-precision solves, embedded/harness.cpp).
set -euo pipefail
elf=${1:?usage: $0 ELF [ROOTS]}
roots=${2:-'solve_projected_newton<float>|run_sweeps<float>|(Dense|Riccati)FaceSolver<float, [0-9]+>::'}
interface='solve_projected_newton<float>|run_sweeps<float>|CoordinateSweep<float>::start\('
[ -f "$elf" ] || { echo "$elf: no such firmware" >&2; exit 2; }
arm-none-eabi-objdump -d -C --no-show-raw-insn "$elf" | awk -v roots="$roots" -v interface="$interface" '
  # A function header: "0000d990 <name>:".
  /^[0-9a-f]+ <.*>:$/ {
    current = substr($0, index($0, "<") + 1)
    current = substr(current, 1, length(current) - 2)
    is_code = current !~ /^(typeinfo|vtable) /
    if (is_code) known[current] = 1
    next
  }
  # A call or a tail call: "bl 45788 <__aeabi_dmul>", "b.w 1234 <name+0x10>".
  is_code && ($2 == "bl" || $2 == "b.w") && index($0, "<") {
    target = substr($0, index($0, "<") + 1)
    sub(/>$/, "", target)
    sub(/\+0x[0-9a-f]+$/, "", target)
    if (target != current) calls[current] = calls[current] SUBSEP target
  }
  END {
    helper = "^__aeabi_(d[a-z0-9]+|cd[a-z]+|u?i2d|u?l2d|f2d)$"
    head = 0; tail = 0
    for (f in known) if (f ~ roots) { queue[tail++] = f; parent[f] = "" }
    if (tail == 0) { print "no function matches the roots: " roots > "/dev/stderr"; exit 2 }
    root_count = tail; found = 0; conversions = 0
    while (head < tail) {
      f = queue[head++]
      n = split(calls[f], callees, SUBSEP)
      for (i = 2; i <= n; ++i) {
        g = callees[i]
        if (g ~ helper) {
          if (f ~ interface && g ~ /^__aeabi_(d2f|f2d)$/) ++conversions
          else report(f, g)
        } else if (!(g in parent)) {
          parent[g] = f; queue[tail++] = g
        }
      }
    }
    printf "%d functions reached from %d roots: %d soft-float calls, %d conversions at the interface\n", tail, root_count, found, conversions
    exit found > 0
  }
  # The chain from a root to f, then the helper f calls.
  function report(f, helper_name,   chain, p) {
    chain = f "\n    -> " helper_name
    for (p = parent[f]; p != ""; p = parent[p]) chain = p "\n    -> " chain
    print "soft-float call in a float solve:\n    " chain "\n"
    ++found
  }
'
