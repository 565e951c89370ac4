#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds nldyn's benchmarks in release mode and runs them with repetitions and random
# interleaving, then prints the tables of medians and ratios that BENCHMARKS.md records.
#
#     benchmarks/run.sh [--compiler gcc|clang] [--native] [--repetitions N] [--min-time S]
#                       [--filter REGEX] [--programs "NAME ..."] [--jobs N] [--build-only]
#                       [--out DIR]
#
# Defaults: gcc (g++), -O2 (CMake's Release default of -O3 is replaced), no -march, 5
# repetitions of at least 0.2 s each, every program, 2 build jobs. Build directory:
# build/bench-<compiler>[-native]. --programs builds and runs only the named programs (of:
# fixed_step fixed_step_many_methods model_evaluation adaptive adaptive_many_methods stiff
# allocation sensitivity). A program and its many-methods build (the same cases in a unit
# that also instantiates every method) run alternately, one repetition per round, so that
# both see the same machine. Needs cmake, ninja, Google Benchmark (libbenchmark-dev); Boost
# (libboost-dev) and SUNDIALS (libsundials-dev) add the peers' cases. The raw JSON of each
# program is kept in --out (default: the build directory's bench-results/).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
compiler=gcc
native=0
repetitions=5
min_time=0.2
filter=.
programs="fixed_step fixed_step_many_methods model_evaluation adaptive adaptive_many_methods stiff allocation sensitivity"
jobs=2
build_only=0
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --compiler) compiler="$2"; shift 2 ;;
    --native) native=1; shift ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --programs) programs="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --build-only) build_only=1; shift ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '3,18p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

case "$compiler" in
  gcc) cxx=g++ ;;
  clang) cxx=clang++ ;;
  *) echo "run.sh: --compiler must be gcc or clang" >&2; exit 2 ;;
esac
name="bench-$compiler"
flags=""
if [[ $native -eq 1 ]]; then
  name="$name-native"
  flags="-march=native"
fi
build="$root/build/$name"
out="${out:-$build/bench-results}"

cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" \
  "-DCMAKE_CXX_FLAGS=$flags" \
  -DCMAKE_CXX_COMPILER="$cxx" \
  -DNLDYN_BUILD_BENCHMARKS=ON -DNLDYN_BUILD_TESTS=OFF -DNLDYN_BUILD_EXAMPLES=OFF >/dev/null
# The executable of a program: nldyn_<program>_benchmark, or for a many-methods build
# nldyn_<program>_benchmark_many_methods.
binary_of() {
  case "$1" in
    *_many_methods) echo "nldyn_${1%_many_methods}_benchmark_many_methods" ;;
    *) echo "nldyn_$1_benchmark" ;;
  esac
}
targets=()
for program in $programs; do
  target="$(binary_of "$program")"
  # Targets that this configuration does not define (a peer not found) are skipped.
  if cmake --build "$build" --target help | grep -q "^$target:"; then targets+=("$target"); fi
done
[[ ${#targets[@]} -gt 0 ]] || { echo "run.sh: no program to build" >&2; exit 1; }
targets+=(nldyn_rk4_kernels)  # for callgrind.sh
cmake --build "$build" -j"$jobs" --target "${targets[@]}" >&2
[[ $build_only -eq 1 ]] && exit 0

mkdir -p "$out"
echo "# $("$cxx" --version | head -1), -O2 $flags; $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
run() {  # program repetitions json
  "$build/benchmarks/$(binary_of "$1")" --benchmark_filter="$filter" \
    --benchmark_repetitions="$2" \
    --benchmark_enable_random_interleaving=true \
    --benchmark_min_time="$min_time" \
    --benchmark_format=json --benchmark_out_format=json \
    --benchmark_out="$3" >/dev/null
}
has() { [[ " $programs " == *" $1 "* && -x "$build/benchmarks/$(binary_of "$1")" ]]; }
for program in fixed_step model_evaluation adaptive stiff allocation sensitivity; do
  # Results of an earlier run of a program run now; other programs' results are kept.
  for candidate in "$program" "${program}_many_methods"; do
    has "$candidate" && rm -f "$out/$candidate".*json
  done
  if has "$program" && has "${program}_many_methods"; then
    echo "running $program and ${program}_many_methods, alternately ..." >&2
    for ((round = 1; round <= repetitions; ++round)); do
      run "$program" 1 "$out/$program.r$round.json"
      run "${program}_many_methods" 1 "$out/${program}_many_methods.r$round.json"
    done
    continue
  fi
  for candidate in "$program" "${program}_many_methods"; do
    has "$candidate" || continue
    echo "running $candidate ..." >&2
    repeat=$repetitions
    [[ $candidate == allocation ]] && repeat=1  # counts, not times
    run "$candidate" "$repeat" "$out/$candidate.json"
  done
done
python3 "$root/benchmarks/report.py" "$out"
