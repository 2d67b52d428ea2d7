#!/usr/bin/env bash
# scripts/reproduce.sh --quick end to end, on a small CC NRRD standing in for the CT (no
# download): every step must succeed, every file REPORT.md links must exist, the report
# must say it is quick-mode, and every 'ours' cell of the tables must be a number from a
# run (equal to the paper's to the digit nowhere).
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/bccvol" info --gl >/dev/null 2>&1 || { echo "test_reproduce: skipped: no OpenGL context" >&2; exit 77; }
"$build/bccvol" resample --function sphere --lattice cc --size 24 -q -o "$out/scan.nrrd"
"$src/scripts/reproduce.sh" --quick --quiet --build "$build" --out "$out/results" --ct "$out/scan.nrrd"
python3 - "$out/results" <<'PY'
import csv, glob, json, os, re, sys
res = sys.argv[1]
report = open(os.path.join(res, "REPORT.md")).read()
assert "Quick mode" in report, "the report must say its numbers are quick-mode"
assert "_not produced" not in report, "a section is missing"
links = re.findall(r"\]\(([^)]+)\)", report)
assert len(links) > 20, len(links)
for l in links:
    assert os.path.exists(os.path.join(res, l)), "REPORT.md links %s, which does not exist" % l
for r in csv.DictReader(open(os.path.join(res, "timings.csv"))):
    assert r["status"] == "ok", r
def number(x):
    float(x)
    return x
checked = 0
for name in ("table4.csv", "table4-box0.925.csv"):
    for r in csv.DictReader(open(os.path.join(res, name))):
        number(r["ours"]); number(r["paper"])
        assert r["ours"] != r["paper"], r
        checked += 1
for name in ("table2.csv", "table3.csv"):
    for r in csv.DictReader(open(os.path.join(res, name))):
        assert float(r["ours_fps"]) > 0, r
        number(r["paper_fps"])
        checked += 1
for r in csv.DictReader(open(os.path.join(res, "table1.csv"))):
    if r["registry"] != "n.a.":
        assert r["registry"] == r["shader (measured)"], r
    checked += 1
runs = [json.loads(l) for l in open(os.path.join(res, "table4.jsonl"))]
assert len(runs) == 24, len(runs)
print("test_reproduce: %d table cells checked, %d report links exist" % (checked, len(links)))
PY
