#!/usr/bin/env bash
# Table 4 of the paper (Marschner-Lobb, CC 40^3 and BCC 31x31x62, N = 100000 points):
# all ten rows (prefiltered with bccvol prefilter's defaults where the paper prefilters),
# with and without --pad 4, printed as
# ours | paper | relative difference, and written to results/table4.{md,csv,jsonl}.
# Every registry kernel is run, on the samples and (where it needs one) prefiltered; the
# kernels the paper lacks get rows with an empty paper column (format_table4.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
samples=100000
seed=1
quiet=0
scale=1
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--samples N] [--seed S] [--box-scale S] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --samples) samples=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    # Samples the lattices over [-S,S]^3 instead of [-1,1]^3 (spacing times S), padded so
    # the evaluation box stays covered: tests how the paper's sampling may have differed.
    --box-scale) scale=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "table4.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
load_lattices
mkdir -p "$out/volumes"

name=table4
pads="0 4"
box="-1 -1 -1 1 1 1"
if [ "$scale" != 1 ]; then
  name="table4-box$scale"
  pads=6
  box="-$scale -$scale -$scale $scale $scale $scale"
fi
# Every kernel on the samples, then each one that needs a prefilter prefiltered; BCC first,
# as the paper's table.
all=$(kernels --lattice-order bcc,cc)
prefiltered=$(kernels --lattice-order bcc,cc --where interpolating=false)
jsonl="$out/$name.jsonl.tmp"
: > "$jsonl"
for pad in $pads; do
  step "resample ML onto CC 40^3 and BCC 31x31x62 over [-$scale,$scale]^3 (pad $pad)"
  "$bccvol" resample --function ml --lattice cc --size 40 --pad $pad --box "$box" -o "$out/volumes/ml-cc40-pad$pad.vdb" -q
  "$bccvol" resample --function ml --lattice bcc --size 31x31x62 --pad $pad --box "$box" -o "$out/volumes/ml-bcc31-pad$pad.vdb" -q
  for k in $all; do
    vol=$(by_lattice $k "$out/volumes/ml-cc40-pad$pad.vdb" "$out/volumes/ml-bcc31-pad$pad.vdb")
    step "eval $k (pad $pad, $samples points)"
    # --force: these rows are the samples as they are, prefilter or not (the paper's rows).
    "$bccvol" eval "$vol" --kernel $k --function ml --samples "$samples" --seed "$seed" --force --json >> "$jsonl"
  done
  for k in $prefiltered; do
    vol=$(by_lattice $k "$out/volumes/ml-cc40-pad$pad.vdb" "$out/volumes/ml-bcc31-pad$pad.vdb")
    pre="$out/volumes/$(basename "$vol" .vdb)-$k.vdb"
    step "prefilter for $k, then eval (pad $pad)"
    "$bccvol" prefilter "$vol" --kernel $k --boundary periodic -q -o "$pre"
    "$bccvol" eval "$pre" --kernel $k --function ml --samples "$samples" --seed "$seed" --json >> "$jsonl"
  done
done
mv "$jsonl" "$out/$name.jsonl"
python3 "$here/format_table4.py" --paper "$here/paper/table4.csv" --runs "$out/$name.jsonl" --out "$out" \
  --name "$name" --box-scale "$scale" --bccvol "$bccvol"
