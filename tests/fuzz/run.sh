#!/usr/bin/env bash
# make fuzz: run each libFuzzer target for SECONDS on its seed corpus (tests/fuzz/TARGET/,
# read only; what the fuzzer finds goes to BUILD/corpus/TARGET). Fails on a crash, leak,
# timeout (-timeout, per input) or allocation over the limits, leaving the reproducer in
# BUILD/artifacts/; prints the executions per target.
#
# The vdb target runs OpenVDB in-process, and Debian's OpenVDB 10.0.1 itself crashes or asks
# for absurd allocations on damaged files (what the guarded reader's child contains, docs/
# DESIGN.md §files). So vdb runs in libFuzzer's fork mode, going on past crashes, and each
# crash is then classified: its first frame outside the sanitizer runtime and the C++ library
# inside OpenVDB (or blosc/zlib under it), and `bccvol info` on it one line with exit 1 within
# 10 s (the guard contains it): contained, reported, not a failure; anything else (a crash in
# bccvol's own code, or one the guard lets through) fails.
# Usage: tests/fuzz/run.sh BUILD SECONDS BCCVOL TARGET...
set -euo pipefail
build=$1 seconds=$2 bccvol=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$build/artifacts"
# Third-party leaks only (commented in the file); UBSan reports are errors.
export LSAN_OPTIONS="suppressions=$here/../lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -detect_leaks=1)

# The first frame of a reproducer's report that is neither the sanitizer nor libstdc++.
# An out-of-memory by resident size (-rss_limit_mb) reports libFuzzer's own live buffers,
# not the frames that grew; run once more with a higher resident limit so that the first
# single allocation over -malloc_limit_mb names where the growth was (OpenVDB's topology
# reader, in the cases seen).
first_frame() {
  local run=("${limits[@]}")
  if "$build/bccvol-fuzz-vdb" "${limits[@]}" "$1" 2>&1 | grep -q 'out-of-memory (used: '; then
    run=("${limits[@]/-rss_limit_mb=*/-rss_limit_mb=6144}")
  fi
  "$build/bccvol-fuzz-vdb" "${run[@]}" "$1" 2>&1 | grep -E '^ +#[0-9]+ ' |
    grep -vE ' in (operator new|operator delete|malloc|calloc|realloc|free|__asan|__sanitizer|__interceptor|__cxa|abort|raise|fuzzer::|std::|__gnu_cxx::|__libc|__GI_)' |
    grep -vE '\((/usr/lib/llvm|/lib/x86_64-linux-gnu/libstdc|/lib/x86_64-linux-gnu/libc\.)' | head -1
}

status=0
for t in "$@"; do
  seeds="$here/$t"
  work="$build/corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz-$t.log"
  echo "fuzz $t: ${seconds}s, seeds $(ls "$seeds" | grep -vc README.md) in tests/fuzz/$t" >&2
  if [ "$t" != vdb ]; then
    if "$build/bccvol-fuzz-$t" -max_total_time="$seconds" "${limits[@]}" -print_final_stats=1 \
         -artifact_prefix="$build/artifacts/$t-" "$work" "$seeds" >"$log" 2>&1; then
      runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
      echo "fuzz $t: ok, $runs executions in ${seconds}s, corpus $(ls "$work" | wc -l) inputs" >&2
    else
      echo "fuzz $t: FAILED (see $log; reproducer under $build/artifacts/)" >&2
      grep -E 'ERROR|SUMMARY' "$log" | head -5 >&2 || true
      status=1
    fi
    continue
  fi
  arts="$build/artifacts/vdb"
  rm -rf "$arts"
  mkdir -p "$arts"
  "$build/bccvol-fuzz-vdb" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=0 \
    -max_total_time="$seconds" "${limits[@]}" -artifact_prefix="$arts/" "$work" "$seeds" >"$log" 2>&1 || true
  # Fork mode exits 1 whenever a job crashed, ignored or not: the status lines say what happened.
  last=$(grep -E '^#[0-9]+: .*oom/timeout/crash:' "$log" | tail -1 || true)
  runs=$(echo "$last" | grep -oE '^#[0-9]+' | tr -d '#' || true)
  timeouts=$(echo "$last" | sed -E 's|.*oom/timeout/crash: *[0-9]+/([0-9]+)/.*|\1|')
  if [ -z "$last" ] || [ "${timeouts:-0}" != 0 ]; then
    echo "fuzz vdb: FAILED (${timeouts:-no} timeouts, or no fuzzing at all; see $log)" >&2
    status=1
    continue
  fi
  contained=0 bad=0
  for a in "$arts"/*; do
    [ -e "$a" ] || continue
    frame=$(first_frame "$a" || true)
    err=$(timeout 10 "$bccvol" info "$a" 2>&1 >/dev/null) && code=0 || code=$?
    if echo "$frame" | grep -qE 'openvdb::|libopenvdb|blosc|libz\.' && [ "$code" = 1 ] && [ "$(printf '%s\n' "$err" | wc -l)" = 1 ]; then
      contained=$((contained + 1))
    else
      bad=$((bad + 1))
      echo "fuzz vdb: $a: not contained (first frame: ${frame:-none}; bccvol info: exit $code, '$err')" >&2
    fi
  done
  echo "fuzz vdb: ${runs:-?} executions in ${seconds}s, $contained crash(es) inside OpenVDB contained by the guard," \
       "$bad not contained (reproducers in $arts)" >&2
  [ "$bad" = 0 ] || status=1
done
exit $status
