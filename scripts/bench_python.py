#!/usr/bin/python3
"""make bench: the Python module's Volume.reconstruct against the C++ block path.

For every kernel, 10^6 world points uniform in the box of a Marschner-Lobb volume (CC 64^3,
BCC 40x40x80, made by the CLI): the fastest of --rounds x --repeats runs of bccvol.Volume.reconstruct
(numpy in, numpy out, its checks included) and of bccvol-bench-reconstruct (reconstruct_cpu
on the same points, read from a file). Prints a Markdown table with the ratio
(issue 21's target: at most 1.2x). Run with Debian's /usr/bin/python3 (numpy).
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default=str(pathlib.Path(__file__).resolve().parent.parent / "build"))
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5, help="runs of each per round")
    ap.add_argument("--rounds", type=int, default=3, help="rounds, alternating C++ and Python")
    ap.add_argument("--kernels", default="", help="comma separated (default: every kernel)")
    a = ap.parse_args()
    build = pathlib.Path(a.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import bccvol

    with tempfile.TemporaryDirectory() as tmp:
        vols = {"cc": f"{tmp}/cc.vdb", "bcc": f"{tmp}/bcc.vdb"}
        for kind, size in (("cc", "64"), ("bcc", "40x40x80")):
            subprocess.run([str(build / "bccvol"), "resample", "--function", "ml", "--lattice", kind, "--size", size,
                            "-q", "-o", vols[kind]], check=True)
        rng = np.random.default_rng(1)
        names = a.kernels.split(",") if a.kernels else [k["name"] for k in bccvol.kernels()]
        lattice = {k["name"]: k["lattice"] for k in bccvol.kernels()}
        print(f"{a.points} points, fastest of {a.rounds} x {a.repeats} runs each, {os.cpu_count()} cores\n")
        print("| kernel | volume | C++ block path ns/point | Python reconstruct ns/point | ratio |")
        print("|---|---|---:|---:|---:|")
        worst = 0.0
        for name in names:
            v = bccvol.read(vols[lattice[name]])
            lo, hi = (np.array(c) for c in v.box)
            pts = lo + (hi - lo) * rng.random((a.points, 3))
            pfile = f"{tmp}/points.f64"
            pts.tofile(pfile)
            # Rounds alternate the two, so that a busy spell of a shared machine hits both.
            cpp_best, best = float("inf"), float("inf")
            for _ in range(a.rounds):
                r = subprocess.run([str(build / "bccvol-bench-reconstruct"), vols[lattice[name]], name, pfile,
                                    str(a.repeats)], check=True, capture_output=True, text=True)
                cpp = json.loads(r.stdout)
                cpp_best = min(cpp_best, cpp["seconds"])
                for _ in range(a.repeats):
                    t0 = time.perf_counter()
                    out = v.reconstruct(pts, name, force=True)
                    best = min(best, time.perf_counter() - t0)
            cpp["seconds"], cpp["ns_per_point"] = cpp_best, cpp_best / a.points * 1e9
            # The same numbers, or the comparison means nothing.
            if abs(out.sum() - cpp["sum"]) > 1e-9 * max(1.0, abs(cpp["sum"])):
                raise SystemExit(f"{name}: Python sum {out.sum()!r} != C++ sum {cpp['sum']!r}")
            ratio = best / cpp["seconds"]
            worst = max(worst, ratio)
            print(f"| {name} | {v.kind} {v.size_string} | {cpp['ns_per_point']:.1f} | {best / a.points * 1e9:.1f} "
                  f"| {ratio:.3f} |", flush=True)
        print(f"\nworst ratio {worst:.3f} (target at most 1.2)")


if __name__ == "__main__":
    main()
