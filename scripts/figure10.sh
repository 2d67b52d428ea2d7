#!/usr/bin/env bash
# Figure 10 on a real CT (the paper's carp experiment): BCC and CC versions of a dense CC
# scan with about the same number of samples, made by resampling it (cc-tricubic), then
# the prefiltered quintic box spline and the prefiltered tricubic BCC B-spline on the
# BCC volume against the prefiltered tricubic CC B-spline on the CC one, same view and
# iso-value. The dense scan rendered with cc-tricubic is the reference.
#
# usage: scripts/figure10.sh [--ct FILE.nrrd] [--ratio R] [--iso V] [--build DIR] [--out DIR]
#                            [--quick] [--quiet]
# Default scan: the invesalius head CT (datasets/fetch-ct-head.sh); any CC NRRD works.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
ct=""
ratio=0.3
iso=300   # Hounsfield units: bone
quick=0
quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ct) ct=$2; shift 2 ;;
    --ratio) ratio=$2; shift 2 ;;
    --iso) iso=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --quiet|-q) quiet=1; shift ;;
    *) echo "figure10.sh: unknown argument '$1' (expected --ct FILE, --ratio R, --iso V, --build DIR, --out DIR, --quick, --quiet)" >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
b=$bccvol
if [ -z "$ct" ]; then
  ct="$root/datasets/data/ct-head.nhdr"
  [ -f "$ct" ] || "$root/datasets/fetch-ct-head.sh" "$root/datasets/data" >&2
fi
size=512x512; [ "$quick" = 1 ] && size=128x128
dir="$out/figure10"
mkdir -p "$dir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

step "resample $(basename "$ct") to BCC and CC with $ratio of its samples"
"$b" resample "$ct" --kernel cc-tricubic --filter point --force --lattice bcc --samples-ratio "$ratio" -q -o "$work/bcc.vdb"
"$b" resample "$ct" --kernel cc-tricubic --filter point --force --lattice cc --samples-ratio "$ratio" -q -o "$work/cc.vdb"
step "prefilter for bcc-quintic, bcc-tricubic, cc-tricubic"
"$b" prefilter "$work/bcc.vdb" --kernel bcc-quintic -q -o "$work/bcc-quintic.vdb"
"$b" prefilter "$work/bcc.vdb" --kernel bcc-tricubic -q -o "$work/bcc-tricubic.vdb"
"$b" prefilter "$work/cc.vdb" --kernel cc-tricubic -q -o "$work/cc-tricubic.vdb"
"$b" prefilter "$ct" --kernel cc-tricubic -q -o "$work/dense-cc-tricubic.vdb"

view=(--azimuth 90 --elevation 15 --size "$size" --iso "$iso" -q)
{
  echo "# Figure 10: $(basename "$ct"), iso $iso, $size"
  echo
  echo "Source: $("$b" info "$ct" | sed -n 2p | sed 's/^ *lattice *//'). The paper used the carp CT (BCC 129x129x258"
  echo "≈ 4293k against CC 164^3 ≈ 4411k); here both versions have about $ratio of the scan's samples."
  echo
  echo "| image | lattice | samples | kernel (prefiltered) | render ms |"
  echo "|---|---|---|---|---|"
} > "$dir/figure10.md.tmp"
for item in "bcc-quintic:bcc-quintic" "bcc-tricubic:bcc-tricubic" "cc-tricubic:cc-tricubic" "dense-cc-tricubic:cc-tricubic"; do
  name=${item%%:*}
  kernel=${item##*:}
  step "render $name"
  t0=$(date +%s%N)
  "$b" render "$work/$name.vdb" --kernel "$kernel" "${view[@]}" -o "$dir/$name.png"
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  lat=$("$b" info "$work/$name.vdb" --json | python3 "$here/json_get.py" lattice size samples)
  set -- $lat
  echo "| ![$name]($name.png) | $1 $2 | $3 | $kernel | $ms |" >> "$dir/figure10.md.tmp"
done
echo >> "$dir/figure10.md.tmp"
echo "The last row is the dense scan itself (reference). Render time is the whole command on this machine's GL renderer." >> "$dir/figure10.md.tmp"
mv "$dir/figure10.md.tmp" "$dir/figure10.md"
step "wrote $dir/figure10.md and the images"
