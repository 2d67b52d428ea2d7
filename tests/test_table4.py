#!/usr/bin/env python3
"""The checks of tests/test_table4.sh on the files scripts/table4.sh wrote.
usage: test_table4.py OUT PAPER_CSV BCCVOL"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import lib  # noqa: E402

out, paper_path, bccvol = sys.argv[1:4]
paper = {r["row"]: r for r in lib.read_paper(paper_path)}
registry = lib.kernels(bccvol)
needs_prefilter = [k["name"] for k in registry if not k["interpolating"]]
unlisted = [k for k in registry if k["name"] not in {p["kernel"] for p in paper.values()}]
runs = lib.read_jsonl(out + "/table4.jsonl")
prefiltered = [x for x in runs if x["coefficients"] != "samples"]
assert len(runs) - len(prefiltered) == 2 * len(registry), \
    "expected %d kernels x 2 pads on samples, got %d runs" % (len(registry), len(runs) - len(prefiltered))
assert len(prefiltered) == 2 * len(needs_prefilter), \
    "expected %d prefiltered kernels x 2 pads, got %d" % (len(needs_prefilter), len(prefiltered))
rows = list(csv.DictReader(open(out + "/table4.csv")))
key = {"mu_1": "l1_mean", "sqrt(sigma_1)": "l1_std", "mu_2": "l2_mean", "sqrt(sigma_2)": "l2_std"}
checked = 0
for r in rows:
    if r["row"]:
        p = paper[r["row"]]
        assert r["paper"] == p[key[r["metric"]]], r
        pre = p["prefiltered"] == "yes"
    else:  # a kernel the paper lacks: no paper value
        assert r["kernel"] in {k["name"] for k in unlisted} and r["paper"] == "" and r["rel_diff"] == "", r
        pre = r["prefiltered"] == "yes"
    run = [x for x in runs if x["kernel"] == r["kernel"] and x["pad"] == int(r["pad"])
           and (x["coefficients"] != "samples") == pre]
    assert len(run) == 1, r
    ours = float(r["ours"])
    assert abs(ours - run[0][key[r["metric"]]]) <= 1e-8 * max(1.0, abs(ours)), (r, run[0])
    if r["row"]:
        assert ours != float(r["paper"]), "ours equals the paper to the digit: copied? %r" % r
    checked += 1
unlisted_rows = sum(1 if k["interpolating"] else 2 for k in unlisted)
assert checked == (len(paper) + unlisted_rows) * 4 * 2, checked
print("table4: %d cells checked against their runs" % checked)
