#!/usr/bin/env bash
# Runs every fuzzer of BUILD (make fuzz) for SECONDS each on its corpus: the seeds of
# fuzz/corpus/<harness>/ and a working corpus in BUILD/corpus/<harness>/ that grows run after
# run. Inputs that crash, hang (10 s) or allocate past 2 GB are written to
# fuzz/regressions/<harness>/ and make the run fail; a table of executions ends the run.
# usage: scripts/fuzz.sh BUILD SECONDS [HARNESS ...]   (default: every fuzzer of BUILD)
# RUNS=M in the environment ends each harness after M executions (or SECONDS, the first).
set -uo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD SECONDS [HARNESS ...]}
seconds=${2:?usage: scripts/fuzz.sh BUILD SECONDS [HARNESS ...]}
shift 2
only=" $* "
cd "$(dirname "$0")/.."
# The harnesses' scratch files (loaders that read a path) in memory where there is /dev/shm.
[ -d /dev/shm ] && export TMPDIR=/dev/shm
status=0
rows=()
for fuzzer in "$build"/fuzz/fuzz_*; do
  [ -x "$fuzzer" ] || continue
  h=${fuzzer##*/fuzz_}
  [ $# -eq 0 ] || [[ "$only" == *" $h "* ]] || continue
  mkdir -p "$build/corpus/$h" "fuzz/regressions/$h"
  log="$build/corpus/$h.log"
  echo "fuzz: $h for $seconds s" >&2
  "$fuzzer" -max_total_time="$seconds" ${RUNS:+-runs="$RUNS"} -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="fuzz/regressions/$h/" \
    "$build/corpus/$h" "fuzz/corpus/$h" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  result="clean"
  if [ $rc -ne 0 ]; then
    result="FINDING (exit $rc): $(grep -m1 -E 'ERROR|==[0-9]+==|deadly signal|Test unit written' "$log")"
    status=1
  fi
  rows+=("| $h | ${execs:-?} | ${rate:-?} | $result |")
done
for h in "$@"; do
  [ -x "$build/fuzz/fuzz_$h" ] || { echo "fuzz: no fuzzer fuzz_$h in $build/fuzz" >&2; status=2; }
done
echo "| harness | executions | per second | result |"
echo "|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit $status
