#!/usr/bin/env python3
"""Accuracy against sample count: L1/L2 error of every kernel family on Marschner-Lobb
over a sweep of resolutions (CC n^3 and BCC with about the same sample count), and, read
off the curves, the BCC/CC sample ratio at equal error per family (the paper's "about
30% fewer").

Writes results/sweep.jsonl (one eval --json per line, plus the lattice's sample count)
and results/sample_ratio.{md,csv}. Every number comes from a bccvol run.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

# Families compared at equal error: (label, CC kernel, BCC kernel, prefilter each?).
FAMILIES = [
    ("nearest", "cc-nearest", "bcc-nearest", False),
    ("linear", "cc-trilinear", "bcc-linear", False),
    ("cubic/quintic", "cc-tricubic", "bcc-quintic", False),
    ("cubic/quintic prefiltered", "cc-tricubic", "bcc-quintic", True),
]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r.stdout


def bcc_size_for(cc_n):
    # nz = 2 nx = 2 ny gives isotropic doubled steps over a cube; 2 nx^3 samples.
    nx = max(2, round((cc_n ** 3 / 2.0) ** (1.0 / 3.0)))
    return "%dx%dx%d" % (nx, nx, 2 * nx), nx * nx * 2 * nx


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
    bccvol = os.path.join(a.build, "bccvol")
    if not os.access(bccvol, os.X_OK):
        sys.exit("sweep_accuracy.py: expected the bccvol binary at %s (run make first)" % bccvol)
    os.makedirs(a.out, exist_ok=True)
    sizes = [int(s) for s in a.sizes.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            bsize, bcount = bcc_size_for(n)
            for lattice, size, count in (("cc", str(n), n ** 3), ("bcc", bsize, bcount)):
                vol = os.path.join(tmp, "%s-%s.vdb" % (lattice, size))
                run([bccvol, "resample", "--function", "ml", "--lattice", lattice, "--size", size,
                     "--pad", str(a.pad), "-q", "-o", vol])
                for label, cck, bcck, pre in FAMILIES:
                    k = cck if lattice == "cc" else bcck
                    src = vol
                    if pre:
                        src = os.path.join(tmp, "%s-%s-%s.vdb" % (lattice, size, k))
                        if not os.path.exists(src):
                            run([bccvol, "prefilter", vol, "--kernel", k, "-q", "-o", src])
                    if not a.quiet:
                        print("sweep: %s %s %s%s" % (lattice, size, k, " prefiltered" if pre else ""), file=sys.stderr)
                    cmd = [bccvol, "eval", src, "--kernel", k, "--function", "ml", "--samples", str(a.samples), "--json"]
                    if not pre:
                        cmd.append("--force")  # deliberately the samples, prefilter or not
                    r = json.loads(run(cmd))
                    r.update({"family": label, "lattice_samples": count, "prefiltered": pre})
                    rows.append(r)
    with open(os.path.join(a.out, "sweep.jsonl.tmp"), "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    os.replace(os.path.join(a.out, "sweep.jsonl.tmp"), os.path.join(a.out, "sweep.jsonl"))

    lines = ["# BCC/CC sample ratio at equal error (Marschner-Lobb, pad %d, %d points)" % (a.pad, a.samples), "",
             "| family | metric | CC samples | BCC samples at the same error / CC samples |", "|---|---|---|---|"]
    table = []
    for label, cck, bcck, pre in FAMILIES:
        for metric in ("l1_mean", "l2_mean"):
            cc = sorted((r["lattice_samples"], r[metric]) for r in rows if r["family"] == label and r["lattice"] == "cc")
            bcc = sorted((r["lattice_samples"], r[metric]) for r in rows if r["family"] == label and r["lattice"] == "bcc")
            for n_cc, ratio in equal_error_ratio(cc, bcc):
                lines.append("| %s | %s | %d | %.3f |" % (label, metric, n_cc, ratio))
                table.append([label, metric, n_cc, "%.4f" % ratio])
    lines.append("")
    lines.append("A ratio below 1 means BCC reaches the CC error with fewer samples; the paper's claim is about 0.7.")
    with open(os.path.join(a.out, "sample_ratio.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(a.out, "sample_ratio.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["family", "metric", "cc_samples", "bcc_over_cc_samples"])
        w.writerows(table)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
