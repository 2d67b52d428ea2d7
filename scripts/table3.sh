#!/usr/bin/env bash
# Table 3 of the paper: frames per second of every kernel variant the table has (box
# splines in pp-form; BCC and CC B-splines with NN and LIN fetches) at 512x512, and each
# one's ratio to the trilinear CC B-spline with LIN fetches. Ours from bccvol render --bench
# --no-skip (median ms/frame of N frames after a warm-up, glFinish timing; every sample of
# every ray, without render's default empty-space skipping), the paper's from
# scripts/paper/table3.csv only; written to results/table3.{md,csv,jsonl} and the terminal.
#
# Table 2 is the same measurement on other rows (scripts/table2.sh runs this script with
# --table 2): each table's rows, their variants and which row a ratio divides by are in its
# paper CSV. A registry kernel the paper lacks, of a family the table has, gets that
# family's rows with an empty paper column (format_table3.py).
#
# Datasets: Marschner-Lobb on CC 40^3 / BCC 28x28x56 (the paper's ML), always. Behind flags,
# as they take long on a software renderer: --ct, the head CT of datasets/fetch-ct-head.sh
# (CC as scanned, 256x256x108; BCC resampled to 70% of its samples) standing in for the
# carp; --large, datasets/large-synthetic.sh's volumes of the mouse embryo's size (ML, not the
# scan). Exits 77 when no GL context can be made (ctest reports it skipped).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
data="$root/datasets/data"
table=3
size=512x512
frames=5
step=0.5
gl=auto
ct=0
large=0
quiet=0
usage() {
  echo "usage: $0 [--build DIR] [--out DIR] [--quick] [--size WxH] [--frames N] [--step S]"
  echo "       [--gl auto|egl|osmesa] [--ct] [--large] [--data DIR] [--quiet]"
}
while [ $# -gt 0 ]; do
  case "$1" in
    --table) table=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) size=128x128; frames=3; shift ;;
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --step) step=$2; shift 2 ;;
    --gl) gl=$2; shift 2 ;;
    --ct) ct=1; shift ;;
    --large) large=1; shift ;;
    --data) data=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "table$table.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
name="table$table"
paper="$here/paper/$name.csv"
[ -f "$paper" ] || { echo "$name.sh: expected the paper's values in $paper" >&2; exit 2; }
. "$here/common.sh"
script=$name  # table2.sh runs this script for Table 2
require_gl "$gl"
vols="$out/volumes"
mkdir -p "$vols"

# One line per dataset: name, paper column, CC volume, BCC volume, iso-value.
datasets="$out/$name.datasets.tmp"
step "resample Marschner-Lobb onto CC 40^3 and BCC 28x28x56"
"$bccvol" resample --function ml --lattice cc --size 40 --pad 2 -q -o "$vols/ml-cc40-pad2.vdb"
"$bccvol" resample --function ml --lattice bcc --size 28x28x56 --pad 2 -q -o "$vols/ml-bcc28-pad2.vdb"
echo "ml ml $vols/ml-cc40-pad2.vdb $vols/ml-bcc28-pad2.vdb 0.5" > "$datasets"
if [ "$ct" = 1 ]; then
  "$root/datasets/fetch-ct-head.sh" "$data" >&2
  step "resample the head CT onto BCC with 70% of its samples"
  "$bccvol" resample "$data/ct-head.nhdr" --lattice bcc --samples-ratio 0.7 --kernel cc-trilinear --filter point -q -o "$vols/ct-head-bcc.vdb"
  # 500 HU: bone, the same surface on both lattices (their data ranges, and so the default
  # iso-values, differ after resampling).
  echo "ct-head carp $data/ct-head.nhdr $vols/ct-head-bcc.vdb 500" >> "$datasets"
fi
if [ "$large" = 1 ]; then
  [ -f "$data/large-cc.vdb" ] && [ -f "$data/large-bcc.vdb" ] || "$root/datasets/large-synthetic.sh" "$data" --build "$build" >&2
  echo "large-synthetic mouse $data/large-cc.vdb $data/large-bcc.vdb 0.5" >> "$datasets"
fi

runs="$out/$name.jsonl.tmp"
: > "$runs"
# The paper's rows, then those of the registry's kernels the paper lacks (format_table3.py).
rows=$(python3 "$here/format_table3.py" --paper "$paper" --bccvol "$bccvol" --list-rows)
while read -r ds column cc bcc iso; do
  while read -r row kernel form fetch lattice; do
    vol=$cc; [ "$lattice" = bcc ] && vol=$bcc
    step "$ds: row $row, $kernel $form-form $fetch ($size, $frames frames)"
    # --force: frame rates do not depend on which coefficients the file holds.
    # --no-skip: every sample of every ray, as the paper's renderer takes them.
    json=$("$bccvol" render "$vol" --kernel "$kernel" --form "$form" --fetch "$fetch" --iso "$iso" \
      --size "$size" --step "$step" --bench "$frames" --gl "$gl" --no-skip --force --json)
    echo "{\"dataset\": \"$ds\", \"column\": \"$column\", \"row\": \"$row\", \"run\": $json}" >> "$runs"
  done <<< "$rows"
done < "$datasets"
rm -f "$datasets"
mv "$runs" "$out/$name.jsonl"

python3 "$here/format_table3.py" --paper "$paper" --bccvol "$bccvol" --runs "$out/$name.jsonl" --out "$out" --name "$name"
