#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every libFuzzer harness of the `fuzz` preset for a bounded time from its committed
# corpus (tests/fuzz/corpus/<harness>, read only: new inputs go to a scratch directory), with a
# per-input time limit, and fails on the first finding (crash, sanitizer report, property
# violation, timeout). Prints per harness the executions, the corpus size and the coverage, the
# figures RELIABILITY.md records.
#
#     tests/fuzz/run_fuzzers.sh [build-dir] [seconds-per-harness] [seed]
#
# Without a seed each harness runs for the given time from a random seed: a campaign, which
# may find something new on any run. With a seed each harness makes a fixed number of runs
# (about the given time's worth on a 2-core machine) from that seed, so that the same inputs
# are tried every time: the reproducible check CI makes.
set -euo pipefail

root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/fuzz}"
seconds="${2:-60}"
seed="${3:-}"
# Executions per second of each harness on an idle 2-core machine (RELIABILITY.md), to turn
# seconds into a run count when a seed is given.
declare -A rate=([model_construction]=19000 [model_evaluation]=19000 [integrate]=2000
                 [events]=1500 [switched]=1000 [discrete]=500 [batch]=1000 [ensemble]=1000)
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"

status=0
printf '%-20s %12s %10s %8s %8s\n' harness executions exec/s corpus coverage
# NLDYN_FUZZ_HARNESSES="batch ensemble" runs those harnesses only.
read -r -a harnesses <<<"${NLDYN_FUZZ_HARNESSES:-model_construction model_evaluation integrate events switched discrete batch ensemble}"
for harness in "${harnesses[@]}"; do
  fuzzer="$build/tests/fuzz/${harness}_fuzzer"
  if [[ "$harness" == batch && ! -x "$fuzzer" ]]; then
    echo "run_fuzzers.sh: no batch_fuzzer (the batch layer needs xsimd): skipped" >&2
    continue
  fi
  corpus="$root/tests/fuzz/corpus/$harness"
  mkdir -p "$scratch/$harness" "$scratch/$harness-artifacts"
  log="$scratch/$harness.log"
  if [[ -n "$seed" ]]; then
    budget=(-seed="$seed" -runs=$((seconds * rate[$harness])))
  else
    budget=(-max_total_time="$seconds")
  fi
  if ! "$fuzzer" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$scratch/$harness-artifacts/" "$scratch/$harness" "$corpus" >"$log" 2>&1; then
    echo "run_fuzzers.sh: $harness found a failing input:" >&2
    grep -E "violated|input numbers|runtime error|ERROR|SUMMARY" "$log" | head -20 >&2 || true
    for artifact in "$scratch/$harness-artifacts"/*; do
      [[ -e "$artifact" ]] || continue
      echo "  input (base64): $(base64 -w0 "$artifact")" >&2
    done
    status=1
    continue
  fi
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  coverage=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  size=$(find "$scratch/$harness" "$corpus" -type f | wc -l)
  printf '%-20s %12s %10s %8s %8s\n' "$harness" "$executions" "$rate" "$size" "${coverage:-?}"
done
exit $status
