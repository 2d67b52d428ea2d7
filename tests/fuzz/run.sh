#!/usr/bin/env bash
# make fuzz: run each libFuzzer target for SECONDS on its seed corpus (tests/fuzz/TARGET/,
# read only; what the fuzzer finds goes to BUILD/corpus/TARGET). Fails on the first crash,
# leak, timeout (-timeout, per input) or allocation over the limits, leaving the reproducer in
# BUILD/artifacts/; prints the executions per target.
# Usage: tests/fuzz/run.sh BUILD SECONDS TARGET...
set -euo pipefail
build=$1 seconds=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$build/artifacts"
status=0
for t in "$@"; do
  seeds="$here/$t"
  work="$build/corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz-$t.log"
  echo "fuzz $t: ${seconds}s, seeds $(ls "$seeds" | grep -vc README.md) in tests/fuzz/$t" >&2
  # -rss_limit_mb bounds the whole process, -malloc_limit_mb one allocation: the targets set a
  # 256 MiB budget, so a larger single allocation is a size that escaped the checks.
  if "$build/bccvol-fuzz-$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
       -detect_leaks=1 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$work" "$seeds" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz $t: ok, $runs executions in ${seconds}s, corpus $(ls "$work" | wc -l) inputs" >&2
  else
    echo "fuzz $t: FAILED (see $log; reproducer under $build/artifacts/)" >&2
    grep -E 'ERROR|SUMMARY|==[0-9]+==' "$log" | head -5 >&2 || true
    status=1
  fi
done
exit $status
