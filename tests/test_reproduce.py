#!/usr/bin/env python3
"""The checks of tests/test_reproduce.sh on the results scripts/reproduce.sh --quick wrote.
usage: test_reproduce.py RESULTS PAPER_DIR BCCVOL"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import lib  # noqa: E402

res, paper_dir, bccvol = sys.argv[1:4]
registry = lib.kernels(bccvol)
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
        number(r["ours"])
        if r["row"]:  # a paper row; the kernels the paper lacks have no paper value
            number(r["paper"])
            assert r["ours"] != r["paper"], r
        else:
            assert r["paper"] == "", r
        checked += 1
for name in ("table2", "table3"):
    paper_rows = {p["row"] for p in lib.read_paper(os.path.join(paper_dir, name + ".csv"))}
    for r in csv.DictReader(open(os.path.join(res, name + ".csv"))):
        assert float(r["ours_fps"]) > 0, r
        if r["row"] in paper_rows:
            number(r["paper_fps"])
        else:
            assert r["paper_fps"] == "", r
        checked += 1
for r in csv.DictReader(open(os.path.join(res, "table1.csv"))):
    if r["registry"] != "n.a.":
        assert r["registry"] == r["shader (measured)"], r
    checked += 1
# Table 4b: every cell a number from its run (tests/test_table4b.py checks the rows).
t4b = list(csv.DictReader(open(os.path.join(res, "table4b.csv"))))
assert {r["kernel"] for r in t4b} == {k["name"] for k in registry}, "Table 4b lacks a registry kernel"
for r in t4b:
    number(r["ours"])
    checked += 1
runs = lib.read_jsonl(os.path.join(res, "table4.jsonl"))
# every kernel on the samples and each one that needs a prefilter prefiltered, at 2 pads
expected = 2 * (len(registry) + sum(not k["interpolating"] for k in registry))
assert len(runs) == expected, (len(runs), expected)
print("test_reproduce: %d table cells checked, %d report links exist" % (checked, len(links)))
