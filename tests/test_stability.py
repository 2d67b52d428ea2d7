#!/usr/bin/env python3
"""The checks of tests/test_stability.sh on the files scripts/stability.sh wrote, against
what the registry says of each kernel. usage: test_stability.py OUT BCCVOL"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import lib  # noqa: E402

out, bccvol = sys.argv[1], sys.argv[2]
registry = lib.kernels(bccvol)
kernel = {k["name"]: k for k in registry}
bcc = [k["name"] for k in registry if k["lattice"] == "bcc"]
prefiltered = [k["name"] for k in registry if not k["interpolating"]]
with_epsilon = {k["name"] for k in registry if k["default_epsilon"] != 0}
# kernel -> its quasi-interpolation filters (prefilter --method quasi), for those that have one
quasi = {k["name"]: k["quasi_filters"].split(",") for k in registry if k["quasi_filters"]}
quasi_methods = [(k, "quasi:" + f) for k, fs in quasi.items() for f in fs]
assert prefiltered and with_epsilon, "the registry has no kernel to prefilter or none with an epsilon"

runs = lib.read_jsonl(out + "/stability.jsonl")
by = {}
for r in runs:
    by.setdefault(r["section"], []).append(r)
assert set(by) == {"alternating-points", "alternating", "sweep", "boundary", "float32"} | (
    {"quasi", "quasi-samples"} if quasi else set()), sorted(by)

# 1. alternating: every BCC kernel on the samples, and each one that needs a prefilter
# prefiltered; each as its alternating trait says (both responses must occur, or the check
# would be vacuous).
pts = by["alternating-points"][0]
cls = pts["classes"]
assert len(cls) == len(pts["points"]) == 12, pts
alt = by["alternating"]
assert sorted((r["kernel"], r["coefficients"]) for r in alt) == sorted(
    [(k, "samples") for k in bcc] + [(k, "prefiltered") for k in bcc if k in prefiltered]), alt
assert {kernel[k]["alternating"] for k in bcc} >= {"oscillates", "constant"}, [kernel[k]["alternating"] for k in bcc]
for r in alt:
    v = r["values"]
    assert len(v) == len(cls), r
    mean = lambda c: sum(x for x, k in zip(v, cls) if k == c) / cls.count(c)  # noqa: E731
    trait = kernel[r["kernel"]]["alternating"]
    if trait == "constant":
        assert max(v) - min(v) < 1e-9, ("the registry says constant; not constant", r)
    else:
        assert trait == "oscillates", ("a BCC kernel's alternating trait must be oscillates or constant", r["kernel"], trait)
        assert mean("primary") - mean("secondary") > 0.1, ("the registry says oscillates; does not oscillate", r)
        # an oscillating reconstruction that interpolates (its samples, or prefiltered) gives 1 and 0
        if kernel[r["kernel"]]["interpolating"] or r["coefficients"] == "prefiltered":
            assert abs(mean("primary") - 1) < 1e-6 and abs(mean("secondary")) < 1e-6, ("interpolates 1/0", r)

# 2. sweeps: the noise gain falls strictly with lambda (and with epsilon), for every kernel,
# and does not depend on the noise (it is the filter's; equal to rounding, as the report sums
# in parallel); every setting was evaluated
sw = by["sweep"]
for name in ("lambda", "epsilon"):
    kernels = {r["eval"]["kernel"] for r in sw if r["sweep"] == name}
    assert kernels == (set(prefiltered) if name == "lambda" else with_epsilon), (name, kernels)
    for k in kernels:
        rs = [r for r in sw if r["sweep"] == name and r["eval"]["kernel"] == k]
        gains = {}
        for r in rs:
            x = r["report"][name]
            g = gains.setdefault(x, r["report"]["noise_gain"])
            assert abs(g - r["report"]["noise_gain"]) <= 1e-12 * g, (k, x, g, r["report"]["noise_gain"])
            assert r["eval"]["coefficients"] == k and r["eval"]["pad"] == 4 and r["eval"]["l2_mean"] > 0, r
        xs = sorted(gains)
        assert len(xs) >= 3 and (name == "epsilon" or xs[0] == 0), (k, xs)
        g = [gains[x] for x in xs]
        assert all(a > b for a, b in zip(g, g[1:])), ("noise gain not strictly falling", name, k, list(zip(xs, g)))
assert {r["eval"]["kernel"] for r in sw if r["sweep"] == "samples"} == set(prefiltered)
# ... and every quasi filter at every noise level, its coefficients the kernel's, its
# report's noise gain sqrt(sum of squared taps) (the bench's analytic value below)
sigmas = sorted({r["sigma"] for r in sw})
qs = [r for r in sw if r["sweep"] == "quasi"]
assert sorted((r["eval"]["kernel"], r["report"]["method"], r["sigma"]) for r in qs) == sorted(
    (k, m, s) for k, m in quasi_methods for s in sigmas), qs
for r in qs:
    assert r["eval"]["coefficients"] == r["eval"]["kernel"] and r["eval"]["l2_mean"] > 0, r

# 3. boundary: each prefiltered kernel at pad 0, 4 and the reference 16, with a profile
br = by["boundary"]
assert sorted((r["eval"]["kernel"], r["pad"]) for r in br if "method" not in r) == sorted(
    (k, p) for k in prefiltered for p in (0, 4, 16))
assert sorted((r["eval"]["kernel"], r["method"], r["pad"]) for r in br if "method" in r) == sorted(
    (k, m, p) for k, m in quasi_methods for p in (0, 4, 16))
for r in br:
    prof = r["eval"]["profile"]
    assert sum(b["points"] for b in prof) == r["eval"]["samples"], r["eval"]["kernel"]
    assert prof[0]["distance_lo"] == 0 and abs(prof[-1]["distance_hi"] - 1) < 1e-12
    assert r["lattice_step"] > 0, r
    for key in (("noise_gain", "method") if "method" in r else ("min_G", "min_G_eff", "noise_gain", "condition")):
        assert key in r["report"], key
# quasi-interpolation is local: at pad 4 its reconstruction in the box is the pad-16 one, bin
# for bin (the FFT's wrap-around is not; its rows are compared as section 3 says)
qb = {(r["eval"]["kernel"], r["method"], r["pad"]): r["eval"]["profile"] for r in br if "method" in r}
for k, m in quasi_methods:
    assert [b["l2_mean"] for b in qb[(k, m, 4)]] == [b["l2_mean"] for b in qb[(k, m, 16)]], (k, m)
    assert [b["l2_mean"] for b in qb[(k, m, 0)]] != [b["l2_mean"] for b in qb[(k, m, 16)]], (k, m)

# 5. quasi: the samples at pads 0 and 4; per kernel the FFT and each filter, noise and time
if quasi:
    assert sorted((r["eval"]["kernel"], r["pad"]) for r in by["quasi-samples"]) == sorted(
        (k, p) for k in quasi for p in (0, 4))
    q = by["quasi"]
    for case in ("noise", "time"):
        assert sorted((r["kernel"], r["method"]) for r in q if r["case"] == case) == sorted(
            [(k, "fft") for k in quasi] + quasi_methods), (case, q)
    gain = {(r["eval"]["kernel"], r["report"]["method"]): r["report"]["noise_gain"] for r in qs}
    for r in q:
        if r["case"] == "noise":
            assert abs(r["measured_interior"] / r["analytic"] - 1) < 0.03, r
            if r["method"] != "fft":
                assert abs(gain[(r["kernel"], r["method"])] / r["analytic"] - 1) < 1e-5, r  # the report: %.6g
        else:
            assert r["seconds"] > 0 and r["fft_seconds"] > 0 and r["peak_over_input"] > 0, r

# 4. float32: every kernel that needs a prefilter, in registry order; nonzero and tiny
fl = by["float32"]
assert [r["kernel"] for r in fl] == prefiltered, fl
for r in fl:
    assert 0 < r["max_diff"] < 1e-5, r
    assert r["l2_difference"] != 0 and abs(r["l2_difference"]) < 1e-4 * r["l2_double"], r
    assert 0 < r["max_rounding"] <= r["max_coefficient"] * 2 ** -24 * 1.0001, r

# The files: the CSV is a table of numbers; the Markdown has every section and its verdicts,
# and the three the paper predicts hold.
rows = list(csv.DictReader(open(out + "/stability.csv")))
assert rows and all(float(r["value"]) == float(r["value"]) for r in rows)
assert {r["section"] for r in rows} >= {"alternating", "sweep-lambda", "sweep-epsilon", "sweep-samples", "boundary", "float32"}
md = open(out + "/stability.md").read()
for h in ("## 1. The alternating example", "## 2. Noise", "### Turn points", "## 3. The boundary", "## 4. Float32",
          "## 5. Quasi-interpolation"):
    assert h in md, h
verdicts = [l for l in md.splitlines() if l.startswith("**Verdict:")]
assert len(verdicts) == 5, verdicts
for v in (verdicts[0], verdicts[1], verdicts[3], verdicts[4]):
    assert v.startswith("**Verdict: holds**"), v
assert verdicts[2].startswith(("**Verdict: holds**", "**Verdict: does NOT hold everywhere**")), verdicts[2]
print("stability: %d runs checked, verdicts hold" % len(runs))
