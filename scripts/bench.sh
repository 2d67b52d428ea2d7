#!/usr/bin/env bash
# make bench: kernel evaluation speed (ratios in one run), the peak memory of a 256^3
# CC -> BCC resample, the prefilter in double and single precision (time against an FFT
# round trip, memory, Table 4), resampling against Teem, and rendered frames with and
# without empty-space skipping, the least-squares cost against resample plus prefilter
# (scripts/bench_least_squares_cost.py), and the least-squares peer bench against splineops (pip, in
# BUILD/bench-venv, made on the first run; scripts/bench_splineops.py); written to results/bench.txt.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "bench.sh: unknown argument '$1' (expected --build DIR, --out DIR)" >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
for b in bccvol-bench bccvol-bench-prefilter bccvol-bench-least-squares; do
  [ -x "$build/$b" ] || { echo "bench.sh: expected $build/$b (build the $b target)" >&2; exit 1; }
done
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# bccvol bench, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
  "$build/bccvol-bench" --json-out "$out/bench.json"
  echo
  echo "python module: Volume.reconstruct against the C++ block path (docs/results/2026-12-25-python.md):"
  /usr/bin/python3 "$here/bench_python.py" --build "$build"
  echo
  echo "resample peak memory (max RSS of the process):"
  python3 "$here/peak_rss.py" "$bccvol" resample --function ml --lattice cc --size 256 -o "$tmp/cc256.vdb" -q
  python3 "$here/peak_rss.py" "$bccvol" resample "$tmp/cc256.vdb" --kernel cc-tricubic --filter point --force --lattice bcc --samples-ratio 0.7 -o "$tmp/bcc.vdb" -q
  python3 "$here/peak_rss.py" "$bccvol" resample "$tmp/cc256.vdb" --kernel cc-tricubic --lattice bcc --samples-ratio 0.7 -o "$tmp/bcc-lowpass.vdb" -q
  "$bccvol" info "$tmp/bcc.vdb" | sed -n 2,4p
  echo
  "$build/bccvol-bench-prefilter"
  echo
  # The CLI reads VDB files in a child (docs/DESIGN.md §files): count bccvol plus its reader.
  echo "prefilter peak memory through the CLI, BCC 203x203x406 (VDB in and out):"
  "$bccvol" resample --function ml --lattice bcc --size 203x203x406 -o "$tmp/bcc203.vdb" -q
  input=$(( $("$bccvol" info "$tmp/bcc203.vdb" --json | python3 "$here/json_get.py" stored) * 4 ))
  for k in $(kernels --where interpolating=false --where lattice=bcc); do
    for p in double single; do
      python3 "$here/peak_rss.py" --tree --of "$input" "$bccvol" prefilter "$tmp/bcc203.vdb" --kernel "$k" --precision $p --boundary periodic -q -o "$tmp/pre.vdb"
    done
  done
  rm -f "$tmp/bcc203.vdb" "$tmp/pre.vdb"
  echo
  "$here/bench_resample_teem.sh" --build "$build"
  echo
  "$here/bench_render_skip.sh" --build "$build"
  echo
  python3 "$here/bench_least_squares_cost.py" --build "$build" --scan "$(ct_head)"
  echo
  /usr/bin/python3 "$here/bench_splineops.py" --build "$build" --scan "$(ct_head)" --json "$out/bench_splineops.json"
} | tee "$out/bench.txt"
