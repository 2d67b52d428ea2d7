#!/usr/bin/env bash
# Figure 9 of the paper on a real CT: close-ups of the scan stored on a BCC lattice with
# about 1.95 M samples (the paper's carp; here the CT head), reconstructed with the linear
# box spline, the quintic box spline on the samples (no prefilter: `--force`) and the
# quintic box spline prefiltered. The BCC volume is made as `bccvol resample` makes it by
# default (low-pass to the BCC zone, cc-tricubic prefilter). Beside each image its error
# against the dense scan (eval --reference: RMSE, PSNR, max; default margin, every scan
# point). The dense scan, cc-tricubic prefiltered, is the reference image. Beside each
# render, an axial slice through the same volume (bccvol slice --reference: the scan, the
# reconstruction and the error map) at the camera target's height.
# Close-up camera: on the face's nasal bridge and orbits of the CT head (thin bone, the
# most detail at the bone iso-value), given as fractions of the scan's box so that another
# scan gets the same framing of its own box (--target, --eye).
#
# usage: scripts/figure9.sh [--ct FILE] [--samples N] [--iso V] [--target fx,fy,fz]
#                           [--eye fx,fy,fz] [--fov DEG] [--build DIR] [--out DIR] [--quick] [--quiet]
# --quick: 256x256 images. A scan with fewer than N / 0.3 samples is resampled to 0.3 of its
# own samples instead of N (the test's synthetic scans), and the page says so.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
ct=""
samples=1950000
iso=300   # Hounsfield units: bone
target=0.5,0.78,0.44
eye=0.5,1.35,0.69
fov=35
quick=0
quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ct) ct=$2; shift 2 ;;
    --samples) samples=$2; shift 2 ;;
    --iso) iso=$2; shift 2 ;;
    --target) target=$2; shift 2 ;;
    --eye) eye=$2; shift 2 ;;
    --fov) fov=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --quiet|-q) quiet=1; shift ;;
    *) echo "figure9.sh: unknown argument '$1' (expected --ct FILE, --samples N, --iso V, --target F, --eye F, --fov DEG, --build DIR, --out DIR, --quick, --quiet)" >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
b=$bccvol
require_gl auto
ct=$(ct_head "$ct")
[ -f "$ct" ] || { echo "figure9.sh: expected a scan at $ct" >&2; exit 1; }
load_lattices
for k in bcc-linear bcc-quintic cc-tricubic; do by_lattice "$k" x x >/dev/null; done
size=512x512; [ "$quick" = 1 ] && size=256x256
dir="$out/figure9"
mkdir -p "$dir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

read -r scan_samples box <<< "$("$b" info "$ct" --json | python3 -c '
import json, sys
j = json.load(sys.stdin)
print(j["samples"], j["box"].replace(" ", ","))')"
sizing=(--total-samples "$samples")
sizing_note="about $samples samples (the paper: about 1.95 M)"
if [ "$scan_samples" -lt "$(awk -v n="$samples" 'BEGIN { printf "%d", n / 0.3 }')" ]; then
  sizing=(--samples-ratio 0.3)
  sizing_note="0.3 of the scan's samples, which are fewer than $samples / 0.3"
fi
# The camera: fractions of the box to world points.
lookat=$(python3 -c '
import sys
box = [float(x) for x in sys.argv[1].split(",")]
def world(f):
    f = [float(x) for x in f.split(",")]
    if len(f) != 3:
        sys.exit("figure9.sh: expected fx,fy,fz, given " + sys.argv[2])
    return [box[a] + f[a] * (box[a + 3] - box[a]) for a in range(3)]
print(",".join("%.4f" % x for x in world(sys.argv[3]) + world(sys.argv[2])) + ",0,0,1")' "$box" "$target" "$eye")
slice_z=$(echo "$lookat" | cut -d, -f6)

step "resample $(basename "$ct") to BCC (${sizing[*]}), prefilter for bcc-quintic"
"$b" resample "$ct" --lattice bcc "${sizing[@]}" -q -o "$work/bcc.vdb"
"$b" prefilter "$work/bcc.vdb" --kernel bcc-quintic --boundary periodic -q -o "$work/bcc-quintic.vdb"
"$b" prefilter "$ct" --kernel cc-tricubic --boundary periodic -q -o "$work/dense.vdb"
set -- $("$b" info "$work/bcc.vdb" --json | python3 "$here/json_get.py" size samples)
bcc_size=$1 bcc_samples=$2

view=(--lookat "$lookat" --fov "$fov" --size "$size" --iso "$iso" -q)
{
  echo "# Figure 9: $(basename "$ct") on BCC $bcc_size ($bcc_samples samples), iso $iso, close-up"
  echo
  echo "The BCC volume: \`bccvol resample SCAN --lattice bcc ${sizing[*]}\` ($sizing_note; resample's"
  echo "default low-pass and cc-tricubic prefilter). Camera \`--lookat $lookat --fov $fov\`. Errors:"
  echo "\`bccvol eval VOLUME --kernel K --reference SCAN\` (default margin, every scan point inside it)."
  echo
  echo "| panel | image | slice: scan, reconstruction, error | kernel | coefficients | RMSE | PSNR dB | max | render ms |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$dir/figure9.md.tmp"
# panel, volume, kernel, coefficients, extra flags
panels="9a bcc bcc-linear samples -
9b bcc bcc-quintic samples --force
9c bcc-quintic bcc-quintic prefiltered -
9-dense dense cc-tricubic prefiltered -"
while read -r panel vol kernel coefficients flag; do
  extra=(); [ "$flag" = - ] || extra=("$flag")
  step "render panel $panel ($kernel, $coefficients)"
  t0=$(date +%s%N)
  "$b" render "$work/$vol.vdb" --kernel "$kernel" "${extra[@]}" "${view[@]}" -o "$dir/fig$panel.png"
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  if [ "$panel" = 9-dense ]; then
    errors="(reference) |  | "
  else
    set -- $("$b" eval "$work/$vol.vdb" --kernel "$kernel" "${extra[@]}" --reference "$ct" --json |
             python3 "$here/json_get.py" rmse psnr max_error)
    errors="$(printf '%.3f | %.2f | %.4g' "$1" "$2" "$3")"
  fi
  # The axial slice through the camera target, against the scan (the window: the scan's percentiles).
  "$b" slice "$work/$vol.vdb" --kernel "$kernel" "${extra[@]}" --reference "$ct" --axis z --position "$slice_z" \
    -o "$dir/slice$panel.png" > /dev/null
  echo "| $panel | ![fig$panel](fig$panel.png) | ![slice$panel](slice$panel.png) | $kernel | $coefficients | $errors | $ms |" >> "$dir/figure9.md.tmp"
done <<< "$panels"
{
  echo
  echo "The paper's panels: (a) linear box spline, (b) quintic box spline without and (c) with prefiltering."
  echo "Render time is the whole command on this machine's GL renderer."
} >> "$dir/figure9.md.tmp"
mv "$dir/figure9.md.tmp" "$dir/figure9.md"
step "wrote $dir/figure9.md and the images"
