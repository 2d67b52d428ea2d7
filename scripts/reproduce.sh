#!/usr/bin/env bash
# make tables: every table and figure of the paper, the stability study and the charts,
# into results/, ending with results/REPORT.md. --quick finishes in a few minutes (small
# images, fewer points and sizes; the report says which numbers are quick-mode).
#
# usage: scripts/reproduce.sh [--quick] [--build DIR] [--out DIR] [--ct FILE.nrrd] [--quiet]
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
quick=0
quiet=0
ct=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --ct) ct=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) sed -n 2,6p "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (expected --quick, --build DIR, --out DIR, --ct FILE, --quiet)" >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
# Debian's python3 has matplotlib; a python3 earlier on PATH may not.
py=$(chart_python)
[ -n "$py" ] || py=python3
mkdir -p "$out/logs"
timings="$out/timings.csv"
echo "step,seconds,status" > "$timings"
mode=full; [ "$quick" = 1 ] && mode=quick
echo "$mode" > "$out/mode.txt"
q=(); [ "$quick" = 1 ] && q=(--quick)
# The speed tables' real and large volumes (the CT head, the mouse-embryo size class) take
# minutes on a software renderer: full mode only.
big=(--ct --large); [ "$quick" = 1 ] && big=()
samples=100000; [ "$quick" = 1 ] && samples=20000
# Figure 10's equal-RMSE ratio with least squares on both lattices (four fits, the BCC ones
# capped at figure10.sh's --ls-iterations: a few CPU minutes on the CT head): full mode only.
ls=(--least-squares); [ "$quick" = 1 ] && ls=()
# Table 4b's least-squares floor: full mode only. At the table's sizes it is three CPU minutes
# even at --dense 2 and 20 steps, and scripts.table4b (table4b.sh --quick, small lattices)
# already checks the column in make test; quick mode's table says it was skipped.
t4b_ls=(); [ "$quick" = 1 ] && t4b_ls=(--no-least-squares)
sizes="20,25,30,35,40,50,60,70,80"; [ "$quick" = 1 ] && sizes="20,30,40,60"
fetch_ct=0
if [ -z "$ct" ]; then
  fetch_ct=1
  ct="$root/datasets/data/ct-head.nhdr"
fi

# run_step NAME COMMAND...: runs it with its output in logs/NAME.log, times it into
# timings.csv. While $counting is 1 it only counts, so that the progress line knows the
# total before the first step.
counting=0
failed=0
n=0
run_step() {
  local name=$1; shift
  n=$((n + 1))
  [ "$counting" = 0 ] || return 0
  [ "$quiet" = 1 ] || printf '[%2d/%d] %-28s' "$n" "$steps_total" "$name" >&2
  local t0=$(date +%s.%N)
  "$@" > "$out/logs/$name.log" 2>&1
  local rc=$?
  local dt=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  local status=ok; [ $rc = 0 ] || { status="failed($rc)"; failed=$((failed + 1)); }
  printf '%s,%.1f,%s\n' "$name" "$dt" "$status" >> "$timings"
  [ "$quiet" = 1 ] || printf ' %6.1f s  %s\n' "$dt" "$status" >&2
  [ $rc = 0 ] || [ "$quiet" = 1 ] || echo "         see $out/logs/$name.log: $(tail -1 "$out/logs/$name.log")" >&2
}

steps() {
  run_step datasets-ml      "$root/datasets/ml.sh" "$out/data" --build "$build"
  if [ "$fetch_ct" = 1 ]; then
    run_step datasets-ct    "$root/datasets/fetch-ct-head.sh" "$root/datasets/data"
  else
    run_step datasets-ct    "$bccvol" info "$ct"
  fi
  run_step table1           "$here/table1.sh" --build "$build" --out "$out" "${q[@]}"
  run_step table2           "$here/table2.sh" --build "$build" --out "$out" "${q[@]}" "${big[@]}"
  run_step table3           "$here/table3.sh" --build "$build" --out "$out" "${q[@]}" "${big[@]}"
  run_step render-accuracy  "$py" "$here/render_accuracy.py" --build "$build" --out "$out" --samples "$samples"
  run_step table4           "$here/table4.sh" --build "$build" --out "$out" --samples "$samples" --quiet
  run_step table4-box0.925  "$here/table4.sh" --build "$build" --out "$out" --samples "$samples" --box-scale 0.925 --quiet
  run_step table4b          "$here/table4b.sh" --build "$build" --out "$out" --samples "$samples" --quiet "${t4b_ls[@]}"
  run_step figures-7-8      "$here/figures.sh" --build "$build" --out "$out" "${q[@]}"
  run_step figure-10        "$here/figure10.sh" --build "$build" --out "$out" --ct "$ct" "${q[@]}" "${ls[@]}"
  run_step figure-9         "$here/figure9.sh" --build "$build" --out "$out" --ct "$ct" "${q[@]}"
  run_step scan-filters     "$py" "$here/scan_filters.py" --build "$build" --out "$out" --ct "$ct" "${q[@]}" --quiet
  run_step stability        "$here/stability.sh" --build "$build" --out "$out" "${q[@]}" --quiet
  run_step sweep            "$py" "$here/sweep_accuracy.py" --build "$build" --out "$out" --sizes "$sizes" --samples "$samples" --quiet
  run_step scaling          "$py" "$here/scaling.py" --build "$build" --out "$out" "${q[@]}"
  run_step bench-cpu        "$build/bccvol-bench" --points "$([ "$quick" = 1 ] && echo 50000 || echo 200000)" --json-out "$out/bench.json"
}
counting=1; steps; steps_total=$n
counting=0; n=0; steps
"$py" "$here/charts.py" --results "$out" > "$out/logs/charts.log" 2>&1 || failed=$((failed + 1))
"$py" "$here/report.py" --results "$out" --build "$build" || failed=$((failed + 1))
[ "$quiet" = 1 ] || echo "reproduce: $mode mode, $failed failed step(s); report: $out/REPORT.md" >&2
[ $failed = 0 ]
