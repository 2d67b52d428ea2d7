#!/usr/bin/env bash
# make bench, rendering (issue 12): frame time of `bccvol render` with empty-space skipping
# (the default) and without (--no-skip), for cc-tricubic and bcc-quintic on the CT head
# (iso 300; resampled to BCC at --samples-ratio 1, each prefiltered for its kernel) and on
# Marschner-Lobb (iso 0.5; Table 3's CC 40^3 and BCC 28x28x56, prefiltered). Each round
# renders with and without skipping, alternating; a render's time is its --bench median of
# --frames frames; the report gives the median over --rounds rounds and the ratio, with the
# GL renderer's name. Prints a report on stdout; exits 0 with a "skipped" line when no GL
# context can be made, and leaves the CT head out when it is missing and cannot be fetched.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
data="$root/datasets/data/ct-head.nhdr"
rounds=3
frames=3
size=256x256
gl=auto
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --gl) gl=$2; shift 2 ;;
    *) echo "bench_render_skip.sh: unknown argument '$1' (expected --build DIR, --data FILE.nhdr, --rounds N," \
            "--frames N, --size WxH, --gl auto|egl|osmesa)" >&2; exit 2 ;;
  esac
done
quiet=1
. "$here/common.sh"
echo "render frame time with and without empty-space skipping ($size, --bench $frames, median of $rounds alternating rounds):"
if ! "$bccvol" info --gl="$gl" >/dev/null 2>&1; then
  echo "  skipped: no OpenGL context ($("$bccvol" info --gl="$gl" 2>&1 | head -1))"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# dataset kernel volume iso, one a line.
"$bccvol" resample --function ml --lattice cc --size 40 --pad 2 -q -o "$tmp/ml-cc.vdb"
"$bccvol" resample --function ml --lattice bcc --size 28x28x56 --pad 2 -q -o "$tmp/ml-bcc.vdb"
"$bccvol" prefilter "$tmp/ml-cc.vdb" --kernel cc-tricubic --boundary periodic -q -o "$tmp/ml-cc-tricubic.vdb"
"$bccvol" prefilter "$tmp/ml-bcc.vdb" --kernel bcc-quintic --boundary periodic -q -o "$tmp/ml-bcc-quintic.vdb"
jobs="$tmp/jobs"
{
  echo "ml cc-tricubic $tmp/ml-cc-tricubic.vdb 0.5"
  echo "ml bcc-quintic $tmp/ml-bcc-quintic.vdb 0.5"
} > "$jobs"
data=$(ct_head "$data")
if [ -f "$data" ]; then
  "$bccvol" prefilter "$data" --kernel cc-tricubic --boundary periodic -q -o "$tmp/ct-cc-tricubic.vdb"
  "$bccvol" resample "$data" --lattice bcc --samples-ratio 1 --kernel cc-trilinear -q -o "$tmp/ct-bcc.vdb"
  "$bccvol" prefilter "$tmp/ct-bcc.vdb" --kernel bcc-quintic --boundary periodic -q -o "$tmp/ct-bcc-quintic.vdb"
  echo "ct-head cc-tricubic $tmp/ct-cc-tricubic.vdb 300" >> "$jobs"
  echo "ct-head bcc-quintic $tmp/ct-bcc-quintic.vdb 300" >> "$jobs"
else
  echo "  (no CT head at $data: datasets/fetch-ct-head.sh fetches it; Marschner-Lobb only)"
fi

runs="$tmp/runs.jsonl"
while read -r ds kernel vol iso; do
  for r in $(seq "$rounds"); do
    for mode in skip no-skip; do
      flag=(); [ "$mode" = no-skip ] && flag=(--no-skip)
      json=$("$bccvol" render "$vol" --kernel "$kernel" --iso "$iso" --size "$size" --bench "$frames" --gl "$gl" \
        "${flag[@]}" --json)
      echo "{\"dataset\": \"$ds\", \"mode\": \"$mode\", \"run\": $json}" >> "$runs"
    done
  done
done < "$jobs"

python3 - "$runs" <<'PY'
import json, statistics, sys
runs = [json.loads(line) for line in open(sys.argv[1])]
print("  GL renderer: %s (%s)" % (runs[0]["run"]["gl_renderer"], runs[0]["run"]["gl_path"]))
print("  %-8s %-12s %-16s %5s %12s %12s %8s  %s" % ("dataset", "kernel", "lattice", "iso", "skip ms", "no-skip ms",
                                                   "speed-up", "bricks skippable"))
groups = {}
for r in runs:
    groups.setdefault((r["dataset"], r["run"]["kernel"]), []).append(r)
ratios = {}
for (ds, kernel), rs in groups.items():
    ms = {m: statistics.median(r["run"]["ms_per_frame"] for r in rs if r["mode"] == m) for m in ("skip", "no-skip")}
    first = next(r["run"] for r in rs if r["mode"] == "skip")
    hits = {r["run"]["hits"] for r in rs}
    ratios[(ds, kernel)] = ms["no-skip"] / ms["skip"]
    print("  %-8s %-12s %-16s %5g %12.1f %12.1f %7.2fx  %d of %d (%d^3 voxels)%s" %
          (ds, kernel, first["lattice"] + " " + first["size"], first["iso"], ms["skip"], ms["no-skip"],
           ratios[(ds, kernel)], first["skip_bricks_skippable"], first["skip_bricks"], first["skip_brick_voxels"],
           "" if len(hits) == 1 else "; FAIL: hit counts differ %s" % sorted(hits)))
ct = [v for (ds, _), v in ratios.items() if ds == "ct-head"]
if ct:
    print("  goal: at least 2x on the CT head for both kernels: %s" % ("met" if min(ct) >= 2 else "NOT met"))
PY
