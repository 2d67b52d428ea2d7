#!/usr/bin/env bash
# scripts/table4b.sh --quick end to end (small lattices, few points): every row the registry
# implies has its run, every cell is that run's number, each coefficient file was made the
# way its row says (the registry's default epsilon, the quasi filter named), and one row
# re-run by hand gives the same number (tests/test_table4b.py).
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$src/scripts/table4b.sh" --build "$build" --out "$out" --quick --quiet > "$out/stdout.txt"
grep -q "^Table 4b" "$out/stdout.txt"
python3 "$src/tests/test_table4b.py" "$out" "$src/scripts/paper/table4.csv" "$build/bccvol"
