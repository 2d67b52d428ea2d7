#!/usr/bin/env bash
# scripts/table4.sh end to end on few points: every row must carry a number from a run in
# the 'ours' column, the paper column must equal paper/table4.csv, and no run may be
# missing.
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$src/scripts/table4.sh" --build "$build" --out "$out" --samples 3000 --quiet > "$out/stdout.txt"
grep -q "Table 4" "$out/stdout.txt"
python3 - "$out" "$src/scripts/paper/table4.csv" <<'PY'
import csv, json, sys
out, paper_path = sys.argv[1], sys.argv[2]
paper = {r["row"]: r for r in csv.DictReader(l for l in open(paper_path) if not l.startswith("#"))}
runs = [json.loads(l) for l in open(out + "/table4.jsonl")]
prefiltered = [x for x in runs if x["coefficients"] != "samples"]
assert len(runs) - len(prefiltered) == 16, "expected 8 kernels x 2 pads on samples, got %d runs" % len(runs)
assert len(prefiltered) == 8, "expected 4 prefiltered kernels x 2 pads, got %d" % len(prefiltered)
rows = list(csv.DictReader(open(out + "/table4.csv")))
key = {"mu_1": "l1_mean", "sqrt(sigma_1)": "l1_std", "mu_2": "l2_mean", "sqrt(sigma_2)": "l2_std"}
checked = 0
for r in rows:
    p = paper[r["row"]]
    assert r["paper"] == p[key[r["metric"]]], r
    pre = p["prefiltered"] == "yes"
    run = [x for x in runs if x["kernel"] == r["kernel"] and x["pad"] == int(r["pad"])
           and (x["coefficients"] != "samples") == pre]
    assert len(run) == 1, r
    ours = float(r["ours"])
    assert abs(ours - run[0][key[r["metric"]]]) <= 1e-8 * max(1.0, abs(ours)), (r, run[0])
    assert ours != float(r["paper"]), "ours equals the paper to the digit: copied? %r" % r
    checked += 1
assert checked == 10 * 4 * 2, checked
print("table4: %d cells checked against their runs" % checked)
PY
grep -q "Boundary effect" "$out/table4.md"
