#!/usr/bin/env bash
# Table 4b: Table 4's measurement (Marschner-Lobb, CC 40^3 and BCC 31x31x62, N = 100000
# points, pad 0 and 4) for the kernels the paper lacks, beside the paper's kernels from
# the same run, each with every kind of coefficients the registry allows: the samples as
# they are; the exact prefilter (bccvol prefilter's defaults, so the registry's
# default_epsilon where the kernel's spectrum has a zero) where the kernel does not
# interpolate; quasi-interpolation (prefilter --method quasi) with each of its quasi_filters;
# and, as a column of its own, each kernel's least-squares coefficients on the same lattice
# from ML's CC sampling --dense times finer (resample --function ml --filter least-squares
# --for K: the approximation floor of the kernel there; --no-least-squares skips it).
# Everything comes from `bccvol kernels --json`: a kernel or filter added there appears here
# unchanged. Written to results/table4b.{md,csv,jsonl} (format_table4b.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
samples=100000
seed=1
quiet=0
least_squares=1
dense=4
ls_iterations=60
cc=40
bcc=31x31x62
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--samples N] [--seed S] [--dense N] [--ls-iterations N] [--no-least-squares] [--quick] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --samples) samples=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --dense) dense=$2; shift 2 ;;
    # The least-squares fits' conjugate-gradient cap (resample --max-iterations): most kernels
    # converge (1e-6) within it; the two-coset B-splines do not (the table gives each residual).
    --ls-iterations) ls_iterations=$2; shift 2 ;;
    --no-least-squares) least_squares=0; shift ;;
    # Small lattices and few points (the ctest check): the same rows, not the paper's sizes.
    # Least squares from a sampling twice as fine, at most 30 steps: seconds, not minutes.
    --quick) cc=16; bcc=12x12x24; samples=3000; dense=2; ls_iterations=30; shift ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "table4b.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
load_lattices
vols="$out/volumes"
mkdir -p "$vols"

all=$(kernels --lattice-order bcc,cc)
prefiltered=$(kernels --lattice-order bcc,cc --where interpolating=false)
quasi_rows=$(kernels --lattice-order bcc,cc --where quasi_filters!= name quasi_filters)
jsonl="$out/table4b.jsonl.tmp"
: > "$jsonl"
# run KERNEL VOLUME INFO METHOD [eval options]: one line {"method", "info" (INFO, the
# coefficient file's bccvol info --json: how its coefficients were made), "run" (eval --json)}.
run() {
  local k=$1 vol=$2 info=$3 method=$4; shift 4
  echo "{\"method\": \"$method\", \"asked_pad\": ${asked_pad:-null}, \"info\": $info, \"run\": $("$bccvol" eval "$vol" --kernel "$k" \
    --function ml --samples "$samples" --seed "$seed" "$@" --json)}" >> "$jsonl"
}
for pad in 0 4; do
  step "resample ML onto CC $cc and BCC $bcc (pad $pad)"
  ccv="$vols/t4b-ml-cc$cc-pad$pad.vdb"
  bccv="$vols/t4b-ml-bcc$bcc-pad$pad.vdb"
  "$bccvol" resample --function ml --lattice cc --size $cc --pad $pad -o "$ccv" -q
  "$bccvol" resample --function ml --lattice bcc --size $bcc --pad $pad -o "$bccv" -q
  ccinfo=$("$bccvol" info "$ccv" --json)
  bccinfo=$("$bccvol" info "$bccv" --json)
  for k in $all; do
    step "eval $k on the samples (pad $pad, $samples points)"
    # --force: the samples as they are, whether the kernel interpolates or not.
    run $k "$(by_lattice $k "$ccv" "$bccv")" "$(by_lattice $k "$ccinfo" "$bccinfo")" samples --force
  done
  for k in $prefiltered; do
    vol=$(by_lattice $k "$ccv" "$bccv")
    pre="$vols/$(basename "$vol" .vdb)-$k.vdb"
    step "prefilter for $k (defaults), then eval (pad $pad)"
    "$bccvol" prefilter "$vol" --kernel $k --boundary periodic -q -o "$pre"
    run $k "$pre" "$("$bccvol" info "$pre" --json)" fft
  done
  while read -r k fs; do
    [ -n "$k" ] || continue
    vol=$(by_lattice $k "$ccv" "$bccv")
    for f in ${fs//,/ }; do
      pre="$vols/$(basename "$vol" .vdb)-$k-quasi-$f.vdb"
      step "quasi-interpolate for $k (filter $f), then eval (pad $pad)"
      "$bccvol" prefilter "$vol" --kernel $k --method quasi --filter $f -q -o "$pre"
      run $k "$pre" "$("$bccvol" info "$pre" --json)" "quasi:$f"
    done
  done <<< "$quasi_rows"
  [ "$least_squares" = 1 ] || continue
  # A floor is a converged fit: the library's tolerance (1e-6), not resample's default stop
  # (1e-4, good enough for a conversion, not for the kernel's floor).
  for k in $all; do
    ls="$vols/t4b-ml-$k-ls-dense$dense-pad$pad.vdb"
    step "least squares for $k from ML sampled $dense times finer, then eval (pad $pad)"
    "$bccvol" resample --function ml --lattice "$(by_lattice $k cc bcc)" --size "$(by_lattice $k "$cc" "$bcc")" \
      --pad $pad --filter least-squares --for $k --dense "$dense" --max-iterations "$ls_iterations" --tolerance 1e-6 -q -o "$ls"
    # The fit sets its own pad (the taps its region reaches): the row is the pad asked for.
    asked_pad=$pad run $k "$ls" "$("$bccvol" info "$ls" --json)" least-squares
  done
done
mv "$jsonl" "$out/table4b.jsonl"
python3 "$here/format_table4b.py" --paper "$here/paper/table4.csv" --runs "$out/table4b.jsonl" --out "$out" \
  --bccvol "$bccvol"
