#!/usr/bin/env python3
"""Cost scaling: wall time of resample, prefilter, eval and render against the sample
count, CC and BCC, with the exponent of a least-squares fit in log-log.

Writes results/scaling.jsonl (one line per command run) and results/scaling.md. Times are
whole commands (process start and file I/O included) except eval and render, whose own
reports are used (reconstruction only; median ms/frame). Eval has a fixed number of
points, so its exponent says how the volume's size alone (caches) changes its cost.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import lib

STEPS = ("resample", "prefilter", "eval", "render")


def kernels_timed(registry):
    """lattice -> kernel: the first BCC kernel that needs a prefilter (every step has work
    to do) and the CC kernel it is compared with."""
    bcc = next(k for k in registry if k["lattice"] == "bcc" and not k["interpolating"])
    return {"cc": bcc["cc_counterpart"], "bcc": bcc["name"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "results"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-render", action="store_true", help="skip render (no GL context)")
    a = ap.parse_args()
    b = lib.bccvol(a.build, "scaling.py")
    kernel = kernels_timed(lib.kernels(b))
    sizes = [16, 24, 32, 48] if a.quick else [32, 48, 64, 96, 128, 192, 256]
    image = "64x64" if a.quick else "256x256"
    render = not a.no_render and subprocess.run([b, "info", "--gl"], capture_output=True).returncode == 0
    # The fixed cost of starting bccvol (libraries, TBB, OpenVDB init): subtracted from the
    # whole-command times so that the fit sees the work that scales.
    startup = min(lib.timed_run([b, "kernels"])[0] for _ in range(5))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            for lat in ("cc", "bcc"):
                k = kernel[lat]
                vol, pre = os.path.join(tmp, "v.vdb"), os.path.join(tmp, "p.vdb")
                t = {}
                t["resample"] = lib.timed_run([b, "resample", "--function", "ml", "--lattice", lat, "--total-samples", str(n ** 3),
                                               "--pad", "2", "-q", "-o", vol])[0] - startup
                info = json.loads(lib.run([b, "info", vol, "--json"]))
                size, samples = info["size"], info["samples"]
                t["prefilter"] = lib.timed_run([b, "prefilter", vol, "--kernel", k, "-q", "-o", pre])[0] - startup
                out = lib.run([b, "eval", pre, "--kernel", k, "--function", "ml", "--samples", "100000", "--json"])
                t["eval"] = json.loads(out)["seconds"]
                if render:
                    out = lib.run([b, "render", pre, "--kernel", k, "--size", image, "--bench", "3", "--json", "-q"])
                    t["render"] = json.loads(out)["ms_per_frame"] / 1000.0
                for step, sec in t.items():
                    rows.append({"step": step, "lattice": lat, "kernel": k, "size": size, "samples": samples, "seconds": sec})
                print("scaling: %s %s %s" % (lat, size, " ".join("%s %.3fs" % kv for kv in t.items())), file=sys.stderr)
    os.makedirs(a.out, exist_ok=True)
    lib.write_jsonl(os.path.join(a.out, "scaling.jsonl"), rows)
    md = ["# Cost against sample count (Marschner-Lobb, pad 2%s)" % (", quick" if a.quick else ""), "",
          "Time fitted as t = c n^a over CC sizes %s^3 and BCC lattices of the same sample count; "
          "prefilter/eval/render with %s (CC) and %s (BCC); render %s, median of 3 frames. "
          "resample and prefilter are whole commands (file I/O included) less bccvol's start-up (%.3f s)."
          % (",".join(map(str, sizes)), kernel["cc"], kernel["bcc"], image, startup), ""]
    fits = []
    for step in STEPS:
        for lat in ("cc", "bcc"):
            pts = [(r["samples"], r["seconds"]) for r in rows if r["step"] == step and r["lattice"] == lat and r["seconds"] > 0]
            if len(pts) < 2:
                continue
            slope, _ = lib.fit_loglog(pts)
            fits.append([step, lat, "%.2f" % slope, "%.3g s" % pts[0][1], "%.3g s" % pts[-1][1]])
    md += lib.md_table(["step", "lattice", "exponent a", "smallest", "largest"], fits)
    md += ["", "An exponent near 1 is time linear in the samples, near 0 independent of them. Expected: resample "
           "and prefilter ~1 (the FFT's n log n reads as slightly above), eval ~0 (a fixed number of points), "
           "render ~1/3 (a fixed image, but the step is one voxel, so a ray takes n^(1/3) steps). Small sizes "
           "are dominated by fixed costs; the quick mode's exponents are low for that reason."]
    lib.write_text(os.path.join(a.out, "scaling.md"), "\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
