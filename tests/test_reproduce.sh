#!/usr/bin/env bash
# scripts/reproduce.sh --quick end to end, on a small CC NRRD standing in for the CT (no
# download): every step must succeed, every file REPORT.md links must exist, the report
# must say it is quick-mode, and every 'ours' cell of the tables must be a number from a
# run (equal to the paper's to the digit nowhere) (tests/test_reproduce.py).
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/bccvol" info --gl >/dev/null 2>&1 || { echo "test_reproduce: skipped: no OpenGL context" >&2; exit 77; }
"$build/bccvol" resample --function sphere --lattice cc --size 24 -q -o "$out/scan.nrrd"
"$src/scripts/reproduce.sh" --quick --quiet --build "$build" --out "$out/results" --ct "$out/scan.nrrd"
python3 "$src/tests/test_reproduce.py" "$out/results" "$src/scripts/paper" "$build/bccvol"
