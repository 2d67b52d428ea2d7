#!/usr/bin/env bash
# Figures 7 and 8 of the paper: Marschner-Lobb at iso 0.5, rendered, and its angular-error
# image (the angle between the reconstructed and the analytic normal, 0 degrees black,
# >= 30 white), for every panel:
#   7a trilinear CC B-spline, CC 40^3      7b linear box spline, BCC 28x28x56
#   7c trilinear BCC B-spline, prefiltered (BCC 28x28x56)
#   8a/8b tricubic CC B-spline, CC 40^3, without / with prefiltering
#   8c/8d quintic box spline, BCC 28x28x56, without / with prefiltering
#   8e tricubic BCC B-spline, prefiltered (BCC 28x28x56)
# The BCC B-splines are prefiltered with bccvol prefilter's default epsilon (1% of G(0), as
# the paper). Writes results/figures/fig<N><panel>.png, fig<N><panel>-error.png and
# figures.{md,csv} with the angle statistics over the hit pixels of every panel.
# Exits 77 when no GL context can be made.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
size=512x512
gl=auto
quiet=0
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--quick] [--size WxH] [--gl auto|egl|osmesa] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) size=128x128; shift ;;
    --size) size=$2; shift 2 ;;
    --gl) gl=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "figures.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
require_gl "$gl"
vols="$out/volumes"
figs="$out/figures"
mkdir -p "$vols" "$figs"

# Pad 4: the prefilter's periodic wrap-around lands in the padding, not in the box.
cc="$vols/ml-cc40-pad4.vdb"
bcc="$vols/ml-bcc28-pad4.vdb"
# panel, kernel, coefficients (the samples, or the kernel's prefilter of them), label: the
# paper's panels.
panels="7a cc-trilinear samples Trilinear_B-spline,_CC_40^3
7b bcc-linear samples Linear_box_spline,_BCC_28x28x56
7c bcc-trilinear prefiltered Trilinear_BCC_B-spline_(prefiltered),_BCC_28x28x56
8a cc-tricubic samples Tricubic_B-spline,_CC_40^3
8b cc-tricubic prefiltered Tricubic_B-spline_(prefiltered),_CC_40^3
8c bcc-quintic samples Quintic_box_spline,_BCC_28x28x56
8d bcc-quintic prefiltered Quintic_box_spline_(prefiltered),_BCC_28x28x56
8e bcc-tricubic prefiltered Tricubic_BCC_B-spline_(prefiltered),_BCC_28x28x56"
step "resample Marschner-Lobb onto CC 40^3 and BCC 28x28x56, prefilter"
"$bccvol" resample --function ml --lattice cc --size 40 --pad 4 -q -o "$cc"
"$bccvol" resample --function ml --lattice bcc --size 28x28x56 --pad 4 -q -o "$bcc"
load_lattices
declare -A prefiltered
while read -r panel kernel coefficients label; do
  src=$(by_lattice "$kernel" "$cc" "$bcc")
  [ "$coefficients" = prefiltered ] && [ -z "${prefiltered[$kernel]:-}" ] || continue
  prefiltered[$kernel]="${src%.vdb}-$kernel.vdb"
  "$bccvol" prefilter "$src" --kernel "$kernel" --boundary periodic -q -o "${prefiltered[$kernel]}"
done <<< "$panels"

runs="$figs/figures.jsonl.tmp"
: > "$runs"
while read -r panel kernel coefficients label; do
  vol=$(by_lattice "$kernel" "$cc" "$bcc")
  [ "$coefficients" = prefiltered ] && vol=${prefiltered[$kernel]}
  step "figure $panel: $kernel on $(basename "$vol")"
  # --force: 8a and 8c reconstruct the samples of a non-interpolating kernel, as the paper.
  json=$("$bccvol" render "$vol" --kernel "$kernel" --iso 0.5 --function ml --size "$size" --gl "$gl" \
    --azimuth 20 --elevation 55 --distance 5.5 --force --json \
    -o "$figs/fig$panel.png" --angle-error "$figs/fig$panel-error.png")
  echo "{\"panel\": \"$panel\", \"label\": \"${label//_/ }\", \"run\": $json}" >> "$runs"
done <<< "$panels"
mv "$runs" "$figs/figures.jsonl"
python3 "$here/format_figures.py" --runs "$figs/figures.jsonl" --out "$figs"
