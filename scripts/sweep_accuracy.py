#!/usr/bin/env python3
"""Accuracy against sample count: L1/L2 error of every kernel family on Marschner-Lobb
over a sweep of resolutions (CC n^3 and BCC with about the same sample count), and, read
off the curves, the BCC/CC sample ratio at equal error per family (the paper's "about
30% fewer").

Writes results/sweep.jsonl (one eval --json per line, plus the lattice's sample count)
and results/sample_ratio.{md,csv}. Every number comes from a bccvol run.
"""
import argparse
import json
import math
import os
import sys
import tempfile

import lib

DEGREE = {0: "nearest", 1: "linear", 2: "quadratic", 3: "cubic", 4: "quartic", 5: "quintic"}


def families(registry):
    """The kernels compared at equal error, from the registry: (label, CC kernel, BCC kernel,
    prefilter?) for every BCC kernel and its cc_counterpart, on the samples, then again
    prefiltered where either needs a prefilter. The two-coset B-splines are left out: they
    reconstruct each coset as a CC lattice (their alternating response is a constant), while
    the paper's sample claim is about the BCC lattice's own kernels against CC's."""
    by_name = {k["name"]: k for k in registry}
    pairs = []
    for b in registry:
        if b["lattice"] != "bcc" or b["family"] == "two-coset-bspline" or not b["cc_counterpart"]:
            continue
        c = by_name[b["cc_counterpart"]]
        words = [DEGREE.get(k["degree"], "degree %d" % k["degree"]) for k in (c, b)]
        # The BCC kernel's name always: several share their degrees (linear: the box spline,
        # the cosine-weighted B-spline, the DC-spline).
        label = "%s (%s)" % (words[0] if words[0] == words[1] else "/".join(words), b["name"])
        pairs.append((label, c, b))
    return ([(label, c, b, False) for label, c, b in pairs]
            + [(label + " prefiltered", c, b, True) for label, c, b in pairs
               if not (c["interpolating"] and b["interpolating"])])


def equal_error_ratio(cc, bcc):
    """cc, bcc: sorted lists of (samples, error). For each CC point inside the BCC range,
    the BCC sample count with the same error (log-log interpolation), divided by the CC
    count. Returns the list of ratios."""
    out = []
    for n_cc, e_cc in cc:
        for (n0, e0), (n1, e1) in zip(bcc, bcc[1:]):
            lo, hi = sorted((e0, e1))
            if lo <= e_cc <= hi and e0 != e1:
                t = (math.log(e_cc) - math.log(e0)) / (math.log(e1) - math.log(e0))
                n = math.exp(math.log(n0) + t * (math.log(n1) - math.log(n0)))
                out.append((n_cc, n / n_cc))
                break
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "results"))
    ap.add_argument("--sizes", default="20,25,30,35,40,50,60,70,80", help="CC n per axis")
    ap.add_argument("--samples", type=int, default=100000)
    ap.add_argument("--pad", type=int, default=4)
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    bccvol = lib.bccvol(a.build, "sweep_accuracy.py")
    fams = families(lib.kernels(bccvol))
    os.makedirs(a.out, exist_ok=True)
    sizes = [int(s) for s in a.sizes.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            # CC n^3, and the BCC lattice bccvol sizes to the same sample count.
            for lattice in ("cc", "bcc"):
                vol = os.path.join(tmp, "%s-%d.vdb" % (lattice, n))
                lib.run([bccvol, "resample", "--function", "ml", "--lattice", lattice, "--total-samples", str(n ** 3),
                         "--pad", str(a.pad), "-q", "-o", vol])
                info = json.loads(lib.run([bccvol, "info", vol, "--json"]))
                size, count = info["size"], info["samples"]
                for label, cck, bcck, pre in fams:
                    kernel = cck if lattice == "cc" else bcck
                    k = kernel["name"]
                    own = pre and not kernel["interpolating"]  # an interpolating kernel's samples are its coefficients
                    src = vol
                    if own:
                        src = os.path.join(tmp, "%s-%s-%s.vdb" % (lattice, size, k))
                        if not os.path.exists(src):
                            lib.run([bccvol, "prefilter", vol, "--kernel", k, "-q", "-o", src])
                    if not a.quiet:
                        print("sweep: %s %s %s%s" % (lattice, size, k, " prefiltered" if own else ""), file=sys.stderr)
                    cmd = [bccvol, "eval", src, "--kernel", k, "--function", "ml", "--samples", str(a.samples), "--json"]
                    if not own:
                        cmd.append("--force")  # deliberately the samples, prefilter or not
                    r = json.loads(lib.run(cmd))
                    r.update({"family": label, "lattice_samples": count, "prefiltered": pre})
                    rows.append(r)
    lib.write_jsonl(os.path.join(a.out, "sweep.jsonl"), rows)

    shown, table = [], []
    for label, _, _, _ in fams:
        for metric in ("l1_mean", "l2_mean"):
            cc = sorted((r["lattice_samples"], r[metric]) for r in rows if r["family"] == label and r["lattice"] == "cc")
            bcc = sorted((r["lattice_samples"], r[metric]) for r in rows if r["family"] == label and r["lattice"] == "bcc")
            for n_cc, ratio in equal_error_ratio(cc, bcc):
                shown.append([label, metric, "%d" % n_cc, "%.3f" % ratio])
                table.append([label, metric, n_cc, "%.4f" % ratio])
    lines = ["# BCC/CC sample ratio at equal error (Marschner-Lobb, pad %d, %d points)" % (a.pad, a.samples), ""]
    lines += lib.md_table(["family", "metric", "CC samples", "BCC samples at the same error / CC samples"], shown)
    lines += ["", "A ratio below 1 means BCC reaches the CC error with fewer samples; the paper's claim is about 0.7."]
    lib.write_text(os.path.join(a.out, "sample_ratio.md"), "\n".join(lines) + "\n")
    lib.write_csv(os.path.join(a.out, "sample_ratio.csv"), ["family", "metric", "cc_samples", "bcc_over_cc_samples"], table)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
