#!/usr/bin/env python3
"""The peer bench of issue 19 (make bench only: it pip-installs): splineops' (EPFL) least-
squares cubic resize against bccvol's cc-tricubic least squares, on the same CC size of a scan
(default: the CT head) and by the same metric, `bccvol eval --reference SCAN` (RMSE over the
scan's grid points inside the target's box less eval's default margin).

- bccvol: build/bccvol-bench-least-squares (the exact separable solve,
  lib/resample/least_squares_separable.h, on eval's region) and, where the CLI has the filter,
  `bccvol resample SCAN --lattice cc --samples-ratio R --filter least-squares --for cc-tricubic`
  with --cli (the general matrix-free solver: minutes on the CT head, so not by default).
- splineops: `resize_degrees(scan, output_size=..., interp_degree=3, analy_degree=3,
  synthe_degree=3)`, the equal-degree projection (the L2-orthogonal projection of the scan's
  interpolating cubic spline onto the coarse cubic spline space); its output is samples of
  that spline, which `bccvol prefilter --kernel cc-tricubic --boundary mirror` turns back into
  the spline's coefficients (splineops extends by mirroring too) before eval measures it.
  Beside it, for context, its `cubic-antialiasing` preset (the oblique projection it
  recommends), its plain cubic interpolation and bccvol's `--filter point` and default.
- CPU time: the resize call alone, and the whole process (reading and writing included).

The venv (default BUILD/bench-venv) is made with Debian's python3 and `pip install
splineops` the first time. Prints a Markdown table; --json FILE writes the rows too.
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(cmd, **kw):
    """Runs cmd; returns (stdout, wall seconds, CPU seconds of the child)."""
    c0, t0 = child_cpu(), time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    wall, cpu = time.perf_counter() - t0, child_cpu() - c0
    if p.returncode != 0:
        sys.exit("bench_splineops.py: %s failed (exit %d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-2000:]))
    return p.stdout, wall, cpu


def read_nhdr(path):
    """The keys of a detached NRRD header (the ones this script writes and reads)."""
    keys = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("NRRD"):
                continue
            k, _, v = line.partition(":")
            keys[k.strip()] = v.strip()
    return keys


# --- the part that runs inside the venv ---------------------------------------------------

def resize_child(args):
    import numpy as np
    from splineops.resize import resize, resize_degrees

    h = read_nhdr(args.scan)
    dtypes = {"int16": "<i2", "short": "<i2", "uint8": "u1", "float": "<f4", "uint16": "<u2"}
    if h.get("encoding", "raw") != "raw" or h.get("type") not in dtypes:
        sys.exit("bench_splineops.py: expected a raw NRRD of %s, given %s %s" % (
            "/".join(dtypes), h.get("encoding"), h.get("type")))
    sizes = [int(s) for s in h["sizes"].split()]
    data_file = os.path.join(os.path.dirname(os.path.abspath(args.scan)), h["data file"])
    scan = np.fromfile(data_file, dtype=dtypes[h["type"]]).reshape(sizes[::-1]).astype(np.float64)
    out_size = [int(s) for s in args.size.split("x")][::-1]  # numpy order: z, y, x
    rows = {}
    for name, call in (
        ("least-squares", lambda: resize_degrees(scan, output_size=out_size, interp_degree=3, analy_degree=3,
                                                 synthe_degree=3)),
        ("cubic-antialiasing", lambda: resize(scan, output_size=out_size, method="cubic-antialiasing")),
        ("cubic", lambda: resize(scan, output_size=out_size, method="cubic")),
    ):
        c0, t0 = time.process_time(), time.perf_counter()
        out = call()
        rows[name] = {"cpu": time.process_time() - c0, "wall": time.perf_counter() - t0}
        raw = os.path.join(args.out, "splineops-%s.raw" % name)
        out.astype("<f4").tofile(raw)
        # splineops' endpoint-aligned scale: the output spans the input's first to last sample,
        # bccvol's CC box convention; the spacings put its samples where bccvol's target has them.
        spacings = [float(s) for s in h["spacings"].split()]
        new = [sp * (n - 1) / (m - 1) for sp, n, m in zip(spacings, sizes, out_size[::-1])]
        with open(os.path.join(args.out, "splineops-%s.nhdr" % name), "w") as f:
            f.write("NRRD0004\n# splineops %s resize of %s\ntype: float\ndimension: 3\nsizes: %s\n"
                    "spacings: %s\nencoding: raw\nendian: little\ndata file: %s\n" % (
                        name, args.scan, " ".join(str(m) for m in out_size[::-1]),
                        " ".join(repr(s) for s in new), os.path.basename(raw)))
    import splineops
    rows["version"] = getattr(splineops, "__version__", "")
    json.dump(rows, sys.stdout)


# --- the driver (Debian's python3, stdlib only) ----------------------------------------------

def venv_python(venv):
    py = os.path.join(venv, "bin", "python")
    if os.path.exists(py):
        probe = subprocess.run([py, "-c", "import splineops.resize"], capture_output=True)
        if probe.returncode == 0:
            return py
    print("bench_splineops.py: making %s (pip install splineops)" % venv, file=sys.stderr)
    subprocess.run(["/usr/bin/python3", "-m", "venv", venv], check=True)
    subprocess.run([py, "-m", "pip", "install", "-q", "splineops"], check=True)
    return py


def bccvol_has_least_squares(bccvol):
    p = subprocess.run([bccvol, "resample", "--help"], capture_output=True, text=True)
    return "least-squares" in p.stdout


def evaluate(bccvol, vol, scan):
    out, _, _ = run([bccvol, "eval", vol, "--kernel", "cc-tricubic", "--reference", scan, "--json"])
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scan", default=os.path.join(ROOT, "datasets", "data", "ct-head.nhdr"))
    ap.add_argument("--ratio", type=float, default=0.5)
    ap.add_argument("--venv", help="default: BUILD/bench-venv")
    ap.add_argument("--json", help="also write the rows to this file")
    ap.add_argument("--cli", action="store_true",
                    help="also resample --filter least-squares (the general solver; over 13 minutes on the CT head "
                         "on 2 shared cores when this was written, so not by default)")
    ap.add_argument("--resize-child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--size", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.resize_child:
        return resize_child(args)

    bccvol = os.path.join(args.build, "bccvol")
    if not os.access(bccvol, os.X_OK):
        sys.exit("bench_splineops.py: expected the bccvol binary at %s (run make first)" % bccvol)
    if not os.path.exists(args.scan):
        subprocess.run([os.path.join(ROOT, "datasets", "fetch-ct-head.sh"), os.path.dirname(args.scan)], check=False)
        if not os.path.exists(args.scan):
            sys.exit("bench_splineops.py: expected the scan at %s (datasets/fetch-ct-head.sh)" % args.scan)
    py = venv_python(args.venv or os.path.join(args.build, "bench-venv"))
    tmp = tempfile.mkdtemp(prefix="bench-splineops-")
    rows = []
    try:
        # The exact separable solve always; resample's least squares (its general solver) too where
        # the CLI has it. The first row is the reference of the ratios.
        ls = os.path.join(tmp, "bccvol-ls.nrrd")
        out, wall, cpu = run([os.path.join(args.build, "bccvol-bench-least-squares"), args.scan, "--kernel",
                              "cc-tricubic", "--samples-ratio", str(args.ratio), "-o", ls])
        solve = json.loads(out)
        ev = evaluate(bccvol, ls, args.scan)
        size = ev["size"]
        rows.append({"method": "bccvol cc-tricubic least squares, exact separable solve (bccvol-bench-least-squares)",
                     "rmse": ev["rmse"], "points": ev["points"], "cpu": solve["solve_cpu_seconds"],
                     "wall": solve["solve_seconds"], "process_cpu": cpu, "process_wall": wall})
        if args.cli and bccvol_has_least_squares(bccvol):
            cli = os.path.join(tmp, "bccvol-ls-cli.nrrd")
            _, wall, cpu = run([bccvol, "resample", args.scan, "--lattice", "cc", "--samples-ratio", str(args.ratio),
                                "--filter", "least-squares", "--for", "cc-tricubic", "-o", cli, "-q"])
            e = evaluate(bccvol, cli, args.scan)
            rows.append({"method": "bccvol resample --filter least-squares --for cc-tricubic", "rmse": e["rmse"],
                         "points": e["points"], "cpu": None, "wall": None, "process_cpu": cpu, "process_wall": wall})
        for name, extra in (("point", ["--filter", "point"]), ("lowpass (default)", [])):
            v = os.path.join(tmp, "bccvol-%s.nrrd" % name.split()[0])
            _, wall, cpu = run([bccvol, "resample", args.scan, "--lattice", "cc", "--samples-ratio", str(args.ratio)] +
                               extra + ["-o", v, "-q"])
            coef = os.path.join(tmp, "bccvol-%s.coef.nrrd" % name.split()[0])
            run([bccvol, "prefilter", v, "--kernel", "cc-tricubic", "-o", coef, "-q"])  # as scan_filters.py does
            e = evaluate(bccvol, coef, args.scan)
            rows.append({"method": "bccvol resample --filter %s, prefiltered" % name, "rmse": e["rmse"], "points": e["points"],
                         "cpu": None, "wall": None, "process_cpu": cpu, "process_wall": wall})
        out, wall, cpu = run([py, os.path.abspath(__file__), "--resize-child", "--scan", args.scan, "--size", size,
                              "--out", tmp])
        peer = json.loads(out)
        for name in ("least-squares", "cubic-antialiasing", "cubic"):
            coef = os.path.join(tmp, "splineops-%s.coef.nrrd" % name)
            run([bccvol, "prefilter", os.path.join(tmp, "splineops-%s.nhdr" % name), "--kernel", "cc-tricubic",
                 "--boundary", "mirror", "-o", coef, "-q"])
            e = evaluate(bccvol, coef, args.scan)
            if e["size"] != size or e["points"] != ev["points"]:
                sys.exit("bench_splineops.py: splineops' %s output is %s with %d points, expected %s with %d" % (
                    name, e["size"], e["points"], size, ev["points"]))
            rows.append({"method": "splineops %s %s" % (peer["version"], name), "rmse": e["rmse"], "points": e["points"],
                         "cpu": peer[name]["cpu"], "wall": peer[name]["wall"], "process_cpu": None, "process_wall": None})
        rows[-3]["process_cpu"], rows[-3]["process_wall"] = cpu, wall  # the child ran all three
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    def f(x, fmt):
        return "" if x is None else fmt % x
    ref = rows[0]["rmse"]
    print("peer bench: %s to cc %s (ratio %g), RMSE by bccvol eval --reference (%d points, default margin)" % (
        os.path.basename(args.scan), size, args.ratio, rows[0]["points"]))
    print("| method | RMSE | / bccvol LS | resize CPU s | resize wall s | process CPU s | process wall s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %.4f | %.4f | %s | %s | %s | %s |" % (
            r["method"], r["rmse"], r["rmse"] / ref, f(r["cpu"], "%.2f"), f(r["wall"], "%.2f"),
            f(r["process_cpu"], "%.2f"), f(r["process_wall"], "%.2f")))
    print("(splineops' process times cover its three resizes and reading the scan in one process)")
    if args.json:
        with open(args.json, "w") as fo:
            json.dump({"scan": args.scan, "size": size, "ratio": args.ratio, "rows": rows}, fo, indent=1)


if __name__ == "__main__":
    main()
