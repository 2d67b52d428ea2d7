#!/usr/bin/env bash
# scripts/stability.sh --quick end to end: the files are well-formed, every section has its
# runs, and the verdicts the paper predicts hold when recomputed from the runs themselves
# (tests/test_stability.py, not read from the Markdown): every BCC kernel reconstructs the
# coset-alternating pattern as the registry's alternating trait says; lambda > 0 lowers the
# noise gain monotonically; storing the coefficients as float32 changes the error by
# something nonzero and tiny.
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$src/scripts/stability.sh" --build "$build" --out "$out" --quick --quiet > "$out/stdout.txt"
for f in stability.md stability.csv stability.jsonl; do [ -s "$out/$f" ] || { echo "missing $f" >&2; exit 1; }; done
grep -q "^# Stability where methods fail" "$out/stdout.txt"
py=""
for p in python3 /usr/bin/python3; do "$p" "$src/scripts/charts.py" --check 2>/dev/null && { py=$p; break; }; done
if [ -n "$py" ]; then
  [ -s "$out/stability.png" ] && [ -s "$out/stability.svg" ] || { echo "chart missing" >&2; exit 1; }
else
  echo "test_stability: python3-matplotlib missing, chart not checked"
fi
python3 "$src/tests/test_stability.py" "$out" "$build/bccvol"
