#!/usr/bin/env bash
# Table 1 of the paper: texture fetches per reconstruction, for every kernel and variant
# (pp and B-form with NN fetches, pp-form with LIN fetches where the kernel has them):
# the registry's number (bccvol kernels), the number the shader itself counts along every
# ray (bccvol render --count-fetches) and the paper's (scripts/paper/table1.csv), written to
# results/table1.{md,csv} and the terminal. Exits 1 when the shader's count differs from the
# registry's anywhere, 77 when no GL context can be made (ctest reports it skipped).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
size=32
gl=auto
quiet=0
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--quick] [--gl auto|egl|osmesa] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) size=12; shift ;;
    --gl) gl=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "table1.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
require_gl "$gl"
mkdir -p "$out/volumes"

# The count per reconstruction does not depend on the data or its size: small volumes.
cc="$out/volumes/ml-cc16.vdb"
bcc="$out/volumes/ml-bcc12.vdb"
"$bccvol" resample --function ml --lattice cc --size 16 --pad 2 -q -o "$cc"
"$bccvol" resample --function ml --lattice bcc --size 12x12x24 --pad 2 -q -o "$bcc"

runs="$out/table1.jsonl.tmp"
: > "$runs"
kernels name lattice fetch_lin |
while read -r k lattice lin; do
  vol=$cc; [ "$lattice" = bcc ] && vol=$bcc
  variants="pp:nn b:nn"; [ "$lin" -gt 0 ] && variants="$variants pp:lin"
  for v in $variants; do
    step "$k ${v%:*}-form ${v#*:}"
    # --force: the count is the same whatever coefficients the file holds.
    "$bccvol" render "$vol" --kernel "$k" --form "${v%:*}" --fetch "${v#*:}" --gl "$gl" --size "${size}x$size" \
      --iso 0.5 --count-fetches --force --json >> "$runs"
  done
done
mv "$runs" "$out/table1.jsonl"

python3 "$here/format_table1.py" --paper "$here/paper/table1.csv" --runs "$out/table1.jsonl" --out "$out"
