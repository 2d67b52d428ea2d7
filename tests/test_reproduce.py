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
# The scan: point against lowpass for every kernel at both ratios, errors from runs.
scan_rows = list(csv.DictReader(open(os.path.join(res, "scan_filters.csv"))))
assert sorted((r["kernel"], r["ratio"]) for r in scan_rows) == sorted(
    (k["name"], ratio) for k in registry for ratio in ("0.7", "0.5")), scan_rows
for r in scan_rows:
    for key in ("rmse_point", "rmse_lowpass", "l2_point", "l2_lowpass"):
        assert float(r[key]) > 0, r
    assert abs(float(r["l2_point"]) - float(r["rmse_point"]) ** 2) <= 1e-4 * float(r["l2_point"]), r
    # Least squares (where measured) minimises the error over every point of eval's region; quick
    # mode evaluates a seeded subset of them, on which the CC kernels' gains (28-76% in L2) dwarf
    # the subset's sampling error.
    if r.get("l2_ls"):
        assert float(r["l2_ls"]) < min(float(r["l2_point"]), float(r["l2_lowpass"])), r
    checked += 1
assert any(r.get("l2_ls") for r in scan_rows), "scan_filters measured no least-squares cell"
# Figures 9 and 10: every image but the reference has its RMSE and PSNR beside it.
for name, images in (("figure9/figure9.md", 3), ("figure10/figure10.md", 6)):
    rows = [l for l in open(os.path.join(res, name)) if l.startswith("| ") and "![" in l]
    measured = [l for l in rows if "(reference)" not in l]
    assert len(measured) == images and len(rows) == images + 1, (name, rows)
    for l in measured:
        cells = [c.strip() for c in l.strip().strip("|").split("|")]
        numbers = [c for c in cells if re.fullmatch(r"-?[0-9.]+", c)]
        assert len(numbers) >= 3, (name, l)  # samples or RMSE, PSNR, ms
        checked += 1
assert "BCC/CC" in open(os.path.join(res, "figure10", "figure10.md")).read()
print("test_reproduce: %d table cells checked, %d report links exist" % (checked, len(links)))
