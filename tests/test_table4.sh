#!/usr/bin/env bash
# scripts/table4.sh end to end on few points: every row must carry a number from a run in
# the 'ours' column, the paper column must equal paper/table4.csv (empty for the kernels
# the paper lacks), and no run may be missing (tests/test_table4.py).
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$src/scripts/table4.sh" --build "$build" --out "$out" --samples 3000 --quiet > "$out/stdout.txt"
grep -q "Table 4" "$out/stdout.txt"
python3 "$src/tests/test_table4.py" "$out" "$src/scripts/paper/table4.csv" "$build/bccvol"
grep -q "Boundary effect" "$out/table4.md"
