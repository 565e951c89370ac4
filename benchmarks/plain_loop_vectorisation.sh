#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# How the compiler vectorised the fixed-step RK4 loops: for each plain loop (compiled in the
# benchmark's unit, and the scalar build of plain_scalar_rk4.cpp) and nldyn's whole-run
# kernel (its own function only: what it calls out of line is not counted), the number of
# instructions in the function, how many use a ymm register, and how
# many are packed-double arithmetic (add/sub/mul/div/fma ...pd, on xmm or ymm). Read from
# the disassembly of a binary that run.sh built:
#
#     benchmarks/plain_loop_vectorisation.sh [binary]
#         (default: build/bench-gcc/benchmarks/nldyn_fixed_step_benchmark)
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
binary="${1:-$root/build/bench-gcc/benchmarks/nldyn_fixed_step_benchmark}"
[[ -x "$binary" ]] || { echo "plain_loop_vectorisation.sh: $binary not found" >&2; exit 1; }

census() {  # label, then a substring of the demangled function name
  objdump -d --no-show-raw-insn -C "$binary" | awk -v label="$1" -v name="$2" '
    /^[0-9a-f]+ <.*>:$/ { inside = index($0, name) > 0; next }
    /^$/ { inside = 0 }
    inside && /^ +[0-9a-f]+:\t/ {
      ++total
      if ($0 ~ /ymm/) ++ymm
      if ($0 ~ /\t(v?(add|sub|mul|div)|vfn?m(add|sub)[0-9]+)pd /) ++packed
    }
    END { printf "%-44s %8d %8d %8d\n", label, total, ymm, packed }'
}

printf '%-44s %8s %8s %8s\n' function instr ymm packed
census "plain_rk4 Pendulum (benchmark unit)" "plain_rk4<nldyn::bench::PlainPendulum, 2ul, void>"
census "plain_rk4 Pendulum (scalar unit)" "plain_rk4<nldyn::bench::PlainPendulum, 2ul, nldyn::bench::(anonymous namespace)::ScalarUnit>"
census "plain_rk4 CartPole (benchmark unit)" "plain_rk4<nldyn::bench::PlainCartPole, 4ul, void>"
census "plain_rk4 CartPole (scalar unit)" "plain_rk4<nldyn::bench::PlainCartPole, 4ul, nldyn::bench::(anonymous namespace)::ScalarUnit>"
census "nldyn_fixed RungeKutta4 Pendulum" "nldyn_fixed<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>, nldyn::ClosedSystem<nldyn::Pendulum"
census "nldyn_fixed RungeKutta4 CartPole" "nldyn_fixed<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>, nldyn::ClosedSystem<nldyn::CartPole"
