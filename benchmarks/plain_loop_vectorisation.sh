#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# How the compiler vectorised the fixed-step RK4 loops: for each plain loop (compiled in the
# benchmark's unit, and the scalar build of plain_scalar_rk4.cpp; with its step function
# when the compiler kept that out of line), nldyn's RK4 step loops
# (integrate and every instantiation of the loop for that system, summed: with and without
# output, whichever of them the compiler kept out of line) and the
# ClosedLoopStepper's step, the number of instructions in the function (what it calls out of
# line is not counted), how many use a ymm register, and how many are packed-double
# arithmetic (add/sub/mul/div/fma ...pd, on xmm or ymm), and its call instructions (libm's
# sin/sincos, and whatever the compiler did not inline). Read from the disassembly of a
# binary that run.sh built:
#
#     benchmarks/plain_loop_vectorisation.sh [binary]
#         (default: build/bench-gcc/benchmarks/nldyn_fixed_step_benchmark)
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
binary="${1:-$root/build/bench-gcc/benchmarks/nldyn_fixed_step_benchmark}"
[[ -x "$binary" ]] || { echo "plain_loop_vectorisation.sh: $binary not found" >&2; exit 1; }

census() {  # label, then substrings of the demangled function names, separated by "|"
  objdump -d --no-show-raw-insn -C "$binary" | awk -v label="$1" -v names="$2" '
    BEGIN { count = split(names, name, "|") }
    /^[0-9a-f]+ <.*>:$/ {
      inside = 0
      for (i = 1; i <= count; ++i) if (index($0, name[i]) > 0) inside = 1
      next
    }
    /^$/ { inside = 0 }
    inside && /^ +[0-9a-f]+:\t/ {
      ++total
      if ($0 ~ /ymm/) ++ymm
      if ($0 ~ /\t(v?(add|sub|mul|div)|vfn?m(add|sub)[0-9]+)pd /) ++packed
      if ($0 ~ /\tcall /) ++calls
    }
    END { printf "%-44s %8d %8d %8d %8d\n", label, total, ymm, packed, calls }'
}

printf '%-44s %8s %8s %8s %8s\n' function instr ymm packed calls
census "plain_rk4 Pendulum (benchmark unit)" "plain_rk4<nldyn::bench::PlainPendulum, 2ul, void>|plain_rk4_step<nldyn::bench::PlainPendulum, 2ul, void>"
census "plain_rk4 Pendulum (scalar unit)" "plain_rk4<nldyn::bench::PlainPendulum, 2ul, nldyn::bench::(anonymous namespace)::ScalarUnit>|plain_rk4_step<nldyn::bench::PlainPendulum, 2ul, nldyn::bench::(anonymous namespace)::ScalarUnit>"
census "plain_rk4 CartPole (benchmark unit)" "plain_rk4<nldyn::bench::PlainCartPole, 4ul, void>|plain_rk4_step<nldyn::bench::PlainCartPole, 4ul, void>"
census "plain_rk4 CartPole (scalar unit)" "plain_rk4<nldyn::bench::PlainCartPole, 4ul, nldyn::bench::(anonymous namespace)::ScalarUnit>|plain_rk4_step<nldyn::bench::PlainCartPole, 4ul, nldyn::bench::(anonymous namespace)::ScalarUnit>"
census "nldyn integrate + step loops RK4 Pendulum" "step_loop_with<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>::Stepper<Eigen::Matrix<double, 2, 1, 0, 2, 1> >, nldyn::ClosedSystem<nldyn::Pendulum<double>, nldyn::ConstantInput|nldyn::integrate<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>, nldyn::ClosedSystem<nldyn::Pendulum<double>, nldyn::ConstantInput"
census "nldyn integrate + step loops RK4 CartPole" "step_loop_with<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>::Stepper<Eigen::Matrix<double, 4, 1, 0, 4, 1> >, nldyn::ClosedSystem<nldyn::CartPole<double>, nldyn::ConstantInput|nldyn::integrate<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>, nldyn::ClosedSystem<nldyn::CartPole<double>, nldyn::ConstantInput"
census "ClosedLoopStepper::step RK4 CartPole" "ClosedLoopStepper<nldyn::ExplicitRungeKutta<nldyn::tableaus::ClassicRungeKutta4>, nldyn::CartPole<double> >::step("
