#!/usr/bin/env python3
"""The error of every kernel on the lattices Tables 2-3 render (Marschner-Lobb, CC 40^3 and
BCC 28x28x56, pad 2), so that frame time can be charted against accuracy: samples for the
interpolating kernels, prefiltered coefficients (default epsilon) for the others.
Writes results/render_accuracy.jsonl, one eval --json per kernel."""
import argparse
import json
import os
import tempfile

import lib
from lib import run


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "results"))
    ap.add_argument("--samples", type=int, default=100000)
    a = ap.parse_args()
    b = lib.bccvol(a.build, "render_accuracy.py")
    kernels = lib.kernels(b)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        vols = {"cc": os.path.join(tmp, "cc.vdb"), "bcc": os.path.join(tmp, "bcc.vdb")}
        run([b, "resample", "--function", "ml", "--lattice", "cc", "--size", "40", "--pad", "2", "-q", "-o", vols["cc"]])
        run([b, "resample", "--function", "ml", "--lattice", "bcc", "--size", "28x28x56", "--pad", "2", "-q", "-o", vols["bcc"]])
        for k in kernels:
            src = vols[k["lattice"]]
            if not k["interpolating"]:
                pre = os.path.join(tmp, k["name"] + ".vdb")
                run([b, "prefilter", src, "--kernel", k["name"], "-q", "-o", pre])
                src = pre
            rows.append(json.loads(run([b, "eval", src, "--kernel", k["name"], "--function", "ml", "--samples", str(a.samples), "--json"])))
    os.makedirs(a.out, exist_ok=True)
    lib.write_jsonl(os.path.join(a.out, "render_accuracy.jsonl"), rows)
    print("render_accuracy: %d kernels evaluated on the Table 2-3 lattices" % len(rows))


if __name__ == "__main__":
    main()
