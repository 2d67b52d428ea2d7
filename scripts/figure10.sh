#!/usr/bin/env bash
# Figure 10 on a real CT (the paper's carp experiment): BCC and CC versions of a dense CC
# scan with about the same number of samples, made by resampling it (cc-tricubic), then
# the prefiltered quintic box spline and the prefiltered tricubic BCC B-spline on the
# BCC volume against the prefiltered tricubic CC B-spline on the CC one, same view and
# iso-value. The dense scan rendered with cc-tricubic is the reference.
# Two rows per image: `point` (pinned: --filter point --force, the raw samples' cubic
# reconstruction point-sampled, so the images do not move) and `lowpass` (resample's
# default: the low-pass to the target's zone and the cc-tricubic prefilter). Beside each
# image its error against the dense scan (eval --reference: RMSE, PSNR, default margin)
# and a slice through the middle of the volume against the scan (bccvol slice --reference),
# and, for the lowpass volumes, the BCC/CC sample ratio at equal RMSE: the BCC volume made
# again at 0.6, 0.8 and 1.25 times the ratio, interpolated log-log to the CC RMSE; the same
# with least squares on both lattices (resample --filter least-squares, with --least-squares:
# bcc-quintic's fit at 1, 0.7 and 0.5 times the ratio, each capped at --ls-iterations
# conjugate-gradient steps, against cc-tricubic's exact separable fit at the ratio).
# --least-squares-only: just the two equal-RMSE tables (default and least squares), no
# images, to results/figure10/equal_error_ls.md.
#
# usage: scripts/figure10.sh [--ct FILE.nrrd] [--ratio R] [--iso V] [--build DIR] [--out DIR]
#                            [--quick] [--least-squares] [--least-squares-only] [--ls-iterations N] [--quiet]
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
least_squares=0
ls_only=0
ls_iterations=6
quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ct) ct=$2; shift 2 ;;
    --ratio) ratio=$2; shift 2 ;;
    --iso) iso=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --least-squares) least_squares=1; shift ;;
    --least-squares-only) least_squares=1; ls_only=1; shift ;;
    --ls-iterations) ls_iterations=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    *) echo "figure10.sh: unknown argument '$1' (expected --ct FILE, --ratio R, --iso V, --build DIR, --out DIR, --quick, --least-squares, --least-squares-only, --ls-iterations N, --quiet)" >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
b=$bccvol
ct=$(ct_head "$ct")
[ -f "$ct" ] || { echo "figure10.sh: expected a scan at $ct" >&2; exit 1; }
size=512x512; [ "$quick" = 1 ] && size=256x256
dir="$out/figure10"
mkdir -p "$dir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

load_lattices
for k in bcc-quintic bcc-tricubic cc-tricubic; do by_lattice "$k" x x >/dev/null; done

# make_volumes NAME LATTICE RATIO FILTER: the volume NAME.vdb and its prefiltered copies
# NAME-KERNEL.vdb for the kernels of its lattice in the figure.
make_volumes() {
  local name=$1 lattice=$2 r=$3 filter=$4 extra=()
  [ "$filter" = point ] && extra=(--force)
  "$b" resample "$ct" --kernel cc-tricubic --filter "$filter" "${extra[@]}" --lattice "$lattice" --samples-ratio "$r" -q -o "$work/$name.vdb"
  local k
  for k in bcc-quintic bcc-tricubic cc-tricubic; do
    [ "$(by_lattice "$k" cc bcc)" = "$lattice" ] || continue
    "$b" prefilter "$work/$name.vdb" --kernel "$k" --boundary periodic -q -o "$work/$name-$k.vdb"
  done
}
# error_of NAME-KERNEL KERNEL: "rmse psnr" of that volume against the dense scan.
error_of() { "$b" eval "$work/$1.vdb" --kernel "$2" --reference "$ct" --json | python3 "$here/json_get.py" rmse psnr; }

# default_ratio_table: the BCC/CC sample ratio at equal RMSE of resample's default (lowpass,
# then each kernel's prefilter), as Markdown on stdout.
default_ratio_table() {
  local curve="$work/curve.txt" f r k name n
  : > "$curve"
  for f in 0.6 0.8 1.25; do
    r=$(awk -v a="$ratio" -v f="$f" 'BEGIN { printf "%.6g", a * f }')
    make_volumes "bcc-x$f" bcc "$r" lowpass
  done
  for k in bcc-quintic bcc-tricubic; do
    for name in bcc-x0.6 bcc-x0.8 bcc-lowpass bcc-x1.25; do
      n=$("$b" info "$work/$name.vdb" --json | python3 "$here/json_get.py" samples)
      echo "$k $n $(error_of "$name-$k" "$k" | cut -d' ' -f1)" >> "$curve"
    done
  done
  n=$("$b" info "$work/cc-lowpass.vdb" --json | python3 "$here/json_get.py" samples)
  echo "cc-tricubic $n $(error_of cc-lowpass-cc-tricubic cc-tricubic | cut -d' ' -f1)" >> "$curve"
  python3 "$here/equal_error.py" --against cc-tricubic < "$curve"
}

# ls_ratio_table: least squares on both lattices (issue 19): each kernel's own L2-best
# coefficients on the scan's points in eval's region (resample --filter least-squares --for
# K). cc-tricubic on CC is the exact separable solve; bcc-quintic is conjugate gradients
# (about 15 s an iteration on the whole CT head on a free core), so its fits are capped at
# --ls-iterations and each says how far its normal residual is from converged (1e-6).
ls_ratio_table() {
  local ls_curve="$work/ls-curve.txt" rows="$work/ls-rows.txt" f r
  : > "$ls_curve"; : > "$rows"
  step "least squares: cc-tricubic on CC at $ratio (exact separable solve)"
  ls_point ls-cc-tricubic cc-tricubic cc "$ratio"
  # Least squares gains more on BCC than on CC here: the BCC curve must reach below the ratio
  # to bracket the CC RMSE.
  for f in 1 0.7 0.5; do
    r=$(awk -v a="$ratio" -v f="$f" 'BEGIN { printf "%.6g", a * f }')
    step "least squares: bcc-quintic on BCC at $r (at most $ls_iterations iterations)"
    ls_point "ls-bcc-quintic-x$f" bcc-quintic bcc "$r"
  done
  echo "**BCC/CC at equal RMSE with least squares on both lattices** (\`resample --filter least-squares --for K"
  echo "--max-iterations $ls_iterations\`, eval's region and default margin, every scan point; normal residual"
  echo "relative to |A^T b|, converged at 1e-6; 0 iterations: the exact separable solve; s: the resample's wall time):"
  echo
  echo "| kernel | lattice | samples | RMSE | iterations | normal residual | s |"
  echo "|---|---|---|---|---|---|---|"
  cat "$rows"
  echo
  awk '$1 == "cc-tricubic" { cc = $3 } { n[NR] = $1; s[NR] = $2; e[NR] = $3 }
    END { printf "At the same ratio: %s %d samples, RMSE %.4f against cc-tricubic least squares %.4f (%d samples): BCC/CC RMSE ratio %.4f.\n\n", n[2], s[2], e[2], cc, s[1], e[2] / cc }' "$ls_curve"
  python3 "$here/equal_error.py" --against cc-tricubic < "$ls_curve"
}
# ls_point NAME KERNEL LATTICE RATIO: "KERNEL SAMPLES RMSE" to $ls_curve, a table row to $rows.
ls_point() {
  local t0 s info n e
  t0=$(date +%s.%N)
  "$b" resample "$ct" --lattice "$3" --samples-ratio "$4" --filter least-squares --for "$2" \
    --max-iterations "$ls_iterations" -q -o "$work/$1.vdb"
  s=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
  info=$("$b" info "$work/$1.vdb" --json)
  n=$(echo "$info" | python3 "$here/json_get.py" samples)
  e=$("$b" eval "$work/$1.vdb" --kernel "$2" --reference "$ct" --json | python3 "$here/json_get.py" rmse)
  echo "$2 $n $e" >> "$ls_curve"
  echo "| $2 | $3 $(echo "$info" | python3 "$here/json_get.py" size) | $n | $(printf '%.4f' "$e") | $(
    echo "$info" | python3 "$here/json_get.py" bccvol:least_squares_iterations) | $(
    echo "$info" | python3 "$here/json_get.py" bccvol:least_squares_residual) | $s |" >> "$rows"
}

if [ "$ls_only" = 1 ]; then
  step "resample $(basename "$ct") to BCC and CC with $ratio of its samples (default lowpass); prefilter"
  make_volumes bcc-lowpass bcc "$ratio" lowpass
  make_volumes cc-lowpass cc "$ratio" lowpass
  {
    echo "# Figure 10's BCC/CC sample ratio at equal RMSE: resample's default and least squares"
    echo
    echo "Scan: $ct ($("$b" info "$ct" | sed -n 2p | sed 's/^ *lattice *//')), ratio $ratio."
    echo
    echo "**Default** (lowpass, each kernel prefiltered; BCC at 0.6, 0.8, 1, 1.25 times the ratio):"
    echo
    default_ratio_table
    echo
    ls_ratio_table
  } > "$dir/equal_error_ls.md.tmp"
  mv "$dir/equal_error_ls.md.tmp" "$dir/equal_error_ls.md"
  step "wrote $dir/equal_error_ls.md"
  exit 0
fi

for filter in point lowpass; do
  step "resample $(basename "$ct") to BCC and CC with $ratio of its samples, --filter $filter; prefilter"
  make_volumes "bcc-$filter" bcc "$ratio" "$filter"
  make_volumes "cc-$filter" cc "$ratio" "$filter"
done
"$b" prefilter "$ct" --kernel cc-tricubic --boundary periodic -q -o "$work/dense-cc-tricubic.vdb"

view=(--azimuth 90 --elevation 15 --size "$size" --iso "$iso" -q)
{
  echo "# Figure 10: $(basename "$ct"), iso $iso, $size"
  echo
  echo "Source: $("$b" info "$ct" | sed -n 2p | sed 's/^ *lattice *//'). The paper used the carp CT (BCC 129x129x258"
  echo "≈ 4293k against CC 164^3 ≈ 4411k); here both versions have about $ratio of the scan's samples."
  echo "Rows \`point\`: the pinned images (\`--filter point --force\`: the raw samples' approximating cubic"
  echo "reconstruction, point-sampled); rows \`lowpass\`: resample's default (low-pass to the target's zone, the"
  echo "cc-tricubic prefilter). RMSE and PSNR: \`bccvol eval VOLUME --kernel K --reference SCAN\` (default margin,"
  echo "every scan point inside it)."
  echo
  echo "| image | slice: scan, reconstruction, error | filter | lattice | samples | kernel (prefiltered) | RMSE | PSNR dB | render ms |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$dir/figure10.md.tmp"
rows="bcc-point-bcc-quintic:bcc-quintic:point bcc-point-bcc-tricubic:bcc-tricubic:point cc-point-cc-tricubic:cc-tricubic:point
bcc-lowpass-bcc-quintic:bcc-quintic:lowpass bcc-lowpass-bcc-tricubic:bcc-tricubic:lowpass cc-lowpass-cc-tricubic:cc-tricubic:lowpass
dense-cc-tricubic:cc-tricubic:reference"
for item in $rows; do
  IFS=: read -r name kernel filter <<< "$item"
  # The point images keep their old names.
  case $filter in point) image=$kernel ;; lowpass) image=lowpass-$kernel ;; *) image=$name ;; esac
  step "render $image"
  t0=$(date +%s%N)
  "$b" render "$work/$name.vdb" --kernel "$kernel" "${view[@]}" -o "$dir/$image.png"
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  lat=$("$b" info "$work/$name.vdb" --json | python3 "$here/json_get.py" lattice size samples)
  set -- $lat
  if [ "$filter" = reference ]; then
    rmse="(reference)"; psnr=""
  else
    set -- $lat $(error_of "$name" "$kernel")
    rmse=$(printf '%.3f' "$4"); psnr=$(printf '%.2f' "$5")
  fi
  label=$filter; [ "$filter" = point ] && label="point, --force"; [ "$filter" = lowpass ] && label="lowpass (default)"
  "$b" slice "$work/$name.vdb" --kernel "$kernel" --reference "$ct" --axis z -o "$dir/slice-$image.png" > /dev/null
  echo "| ![$image]($image.png) | ![slice-$image](slice-$image.png) | $label | $1 $2 | $3 | $kernel | $rmse | $psnr | $ms |" >> "$dir/figure10.md.tmp"
done

step "the BCC/CC sample ratio at equal RMSE (lowpass, the default)"
{
  echo
  echo "The last row is the dense scan itself (reference). Render time is the whole command on this machine's GL renderer."
  echo
  echo "**BCC/CC sample ratio at equal RMSE** (lowpass volumes, each kernel prefiltered): the BCC volume"
  echo "made at 0.6, 0.8, 1 and 1.25 times the ratio, its RMSE interpolated log-log to the CC one's."
  echo
  default_ratio_table
} >> "$dir/figure10.md.tmp"
# Least squares on both lattices: only with --least-squares (four fits, the BCC ones capped at
# --ls-iterations: minutes on the CT head) and where resample has the filter.
if [ "$least_squares" = 0 ] || ! "$b" resample --help 2>/dev/null | grep -q least-squares; then
  why="run figure10.sh --least-squares"; [ "$least_squares" = 0 ] || why="this bccvol's resample has no --filter least-squares"
  printf '\n**BCC/CC at equal RMSE with least squares on both lattices**: not measured (%s).\n' "$why" >> "$dir/figure10.md.tmp"
else
  step "least squares on both lattices: the BCC/CC sample ratio at equal RMSE"
  { echo; ls_ratio_table; } >> "$dir/figure10.md.tmp"
fi
mv "$dir/figure10.md.tmp" "$dir/figure10.md"
step "wrote $dir/figure10.md and the images"
