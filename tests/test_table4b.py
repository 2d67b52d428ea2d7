#!/usr/bin/env python3
"""The checks of tests/test_table4b.sh on the files scripts/table4b.sh --quick wrote.
usage: test_table4b.py OUT PAPER_CSV BCCVOL"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import lib  # noqa: E402

out, paper_path, bccvol = sys.argv[1:4]
registry = lib.kernels(bccvol)
by_name = {k["name"]: k for k in registry}
paper_kernels = {p["kernel"] for p in lib.read_paper(paper_path)}
new = [k for k in registry if k["name"] not in paper_kernels]
assert new, "the registry has no kernel beyond the paper's: Table 4b would be empty"
quasi = {k["name"]: [f for f in k["quasi_filters"].split(",") if f] for k in registry}
assert any(quasi.values()), "no kernel has a quasi filter: the quasi rows would be untested"


def methods(k):
    return ["samples"] + ([] if k["interpolating"] else ["fft"]) + ["quasi:" + f for f in quasi[k["name"]]]


def all_methods(k):  # and the least-squares column (the kernel's floor)
    return methods(k) + ["least-squares"]


runs = lib.read_jsonl(out + "/table4b.jsonl")
def pad_of(r):  # a least-squares fit chooses its file's pad: its row is the pad asked for
    return r["asked_pad"] if r.get("asked_pad") is not None else r["run"]["pad"]


got = sorted((r["run"]["kernel"], r["method"], pad_of(r)) for r in runs)
want = sorted((k["name"], m, pad) for k in registry for m in all_methods(k) for pad in (0, 4))
assert got == want, ("runs differ from the registry's rows", set(got) ^ set(want))

run_of = {}
for r in runs:
    info, e = r["info"], r["run"]
    run_of[(e["kernel"], r["method"], pad_of(r))] = r
    k = by_name[e["kernel"]]
    assert e["size"] == ("16x16x16" if k["lattice"] == "cc" else "12x12x24"), e
    if r["method"] == "samples":
        assert info["coefficients"] == "samples", r
        continue
    assert info["coefficients"] == k["name"] and info["bccvol:prefilter_method"] == r["method"], r
    if r["method"] == "least-squares":  # fitted from the dense sampling, within --quick's cap of 30 steps
        assert "fitted by least squares for %s" % k["name"] in info["bccvol:source"], info
        assert int(info["bccvol:least_squares_iterations"]) <= 30, info
        assert 0 <= float(info["bccvol:least_squares_residual"]) < 1, info
        continue
    if r["method"] == "fft":  # the defaults: the registry's epsilon, exactly
        assert float(info["bccvol:epsilon"]) == k["default_epsilon"], (k["name"], info["bccvol:epsilon"])
    else:  # a sharpening filter (it undoes a smoothing kernel): its gain sqrt(sum w^2) exceeds 1
        assert float(info["bccvol:noise_gain"]) > 1 and "bccvol:epsilon" not in info, info

# Every CSV cell is its run's number; the groups are the registry's kernels split by the paper.
key = {"mu_1": "l1_mean", "sqrt(sigma_1)": "l1_std", "mu_2": "l2_mean", "sqrt(sigma_2)": "l2_std"}
rows = list(csv.DictReader(open(out + "/table4b.csv")))
assert len(rows) == 4 * len(want), (len(rows), len(want))
for c in rows:
    r = run_of[(c["kernel"], c["method"], int(c["pad"]))]
    assert abs(float(c["ours"]) - r["run"][key[c["metric"]]]) <= 1e-8 * max(1.0, abs(float(c["ours"]))), (c, r)
    assert (c["group"] == "Not in the paper") == (c["kernel"] not in paper_kernels), c
md = open(out + "/table4b.md").read()
for k in new:
    assert k["description"] in md, k["name"]
assert "mu_2 floor (LS)" in md and "approximation floor" in md, "the least-squares column or its note is missing"
# A converged fit is a floor: no other coefficients of the kernel on the same lattice do better at
# the random points than 2% below it (the fit minimises the error on the dense grid, the table
# measures at random points: the quadrature's difference). Fits stopped by --quick's cap are
# starred in the table, not held to it; most kernels converge within it.
floors = 0
for (name, m, pad), r in run_of.items():
    f = run_of[(name, "least-squares", pad)]
    if m == "least-squares" or float(f["info"]["bccvol:least_squares_residual"]) > 1e-5:
        continue
    floors += 1
    assert f["run"]["l2_mean"] <= 1.02 * r["run"]["l2_mean"], (name, m, pad, f["run"]["l2_mean"], r["run"]["l2_mean"])
assert floors >= len(registry), "too few converged least-squares fits to check the floor"

# One quasi row by hand: the same volume, filter and points give the same mu_2.
k = next(n for n in quasi if quasi[n])
f = quasi[k][-1]
vol = os.path.join(out, "volumes", "t4b-ml-%s-pad4.vdb" % ("cc16" if by_name[k]["lattice"] == "cc" else "bcc12x12x24"))
coef = os.path.join(out, "byhand.vdb")
lib.run([bccvol, "prefilter", vol, "--kernel", k, "--method", "quasi", "--filter", f, "-q", "-o", coef])
e = json.loads(lib.run([bccvol, "eval", coef, "--kernel", k, "--function", "ml", "--samples", "3000", "--seed", "1",
                        "--json"]))
assert e["l2_mean"] == run_of[(k, "quasi:" + f, 4)]["run"]["l2_mean"], (e, run_of[(k, "quasi:" + f, 4)])
print("table4b: %d runs, %d cells checked" % (len(runs), len(rows)))
