#!/usr/bin/env python3
"""Point against lowpass on a scan (issue 10): the dense CC scan resampled onto BCC and CC
with RATIO of its samples, by `bccvol resample` with --filter point and --filter lowpass
(the default kernel, cc-tricubic, prefiltered: resample's default), then every kernel of
the registry on its lattice (prefiltered with its default epsilon where it does not
interpolate) measured against the dense scan with `eval --reference` (default margin, every
scan point). L2 is `l2_mean` (mu_2, the mean squared error) = RMSE^2, so the two rank alike.

Least squares (issue 19): for every kernel, the coefficients on the same lattice that minimise
its error at exactly the points eval measures: for the kernels the exact separable solve serves
(a tensor profile onto CC) build/bccvol-bench-least-squares on the same size and region
(seconds), for the others `bccvol resample SCAN --filter least-squares --for K` where resample
has that filter and not in --quick, capped at --ls-iterations conjugate-gradient steps (about
15 s a step on the CT head on a free core: uncapped, its 300 steps would take hours a kernel;
the table says each fit's iterations and normal residual); a kernel neither serves gets no
least-squares cell. Its output holds K's coefficients: eval reads
it as it is. ls/point is L2 least squares over L2 point (at most 1 up to the solver's tolerance).

Also, from the same runs, the BCC/CC sample ratio at equal RMSE for each BCC kernel and its
registry cc_counterpart (both prefiltered where they need it), interpolated log-log
between the ratios measured (sweep_accuracy.equal_error_ratio); none where the CC error
falls outside the BCC range.

Writes results/scan_filters.{md,csv,jsonl}. Every number comes from a bccvol run.
usage: scan_filters.py [--ct FILE] [--ratios 0.7,0.5] [--points N] [--build DIR] [--out DIR]
                       [--ls-iterations N] [--quick] [--quiet]
"""
import argparse
import json
import os
import sys
import tempfile

import lib
from sweep_accuracy import equal_error_ratio


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ct", default=os.path.join(root, "datasets", "data", "ct-head.nhdr"),
                    help="the dense CC scan (default: the CT head, fetched if missing)")
    ap.add_argument("--ratios", default="0.7,0.5")
    ap.add_argument("--points", type=int, default=0, help="eval at a seeded subset of N scan points (0: all)")
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--out", default=os.path.join(root, "results"))
    ap.add_argument("--quick", action="store_true", help="20000 points per evaluation")
    ap.add_argument("--ls-iterations", type=int, default=6,
                    help="resample --max-iterations of each general least-squares fit (BCC kernels)")
    ap.add_argument("--quiet", "-q", action="store_true")
    a = ap.parse_args()
    b = lib.bccvol(a.build, "scan_filters.py")
    try:
        ratios = [float(r) for r in a.ratios.split(",")]
    except ValueError:
        sys.exit("scan_filters.py: --ratios: expected comma-separated numbers, given '%s'" % a.ratios)
    if not ratios or not all(0 < r for r in ratios):
        sys.exit("scan_filters.py: --ratios: expected positive numbers, given '%s'" % a.ratios)
    if not os.path.exists(a.ct):
        if a.ct != ap.get_default("ct"):
            sys.exit("scan_filters.py: expected a scan at %s" % a.ct)
        lib.run([os.path.join(root, "datasets", "fetch-ct-head.sh"), os.path.dirname(a.ct)])
    points = a.points or (20000 if a.quick else 0)
    has_ls_filter = "least-squares" in lib.run([b, "resample", "--help"])
    ls_bench = os.path.join(a.build, "bccvol-bench-least-squares")

    def least_squares(kernel, lattice, ratio, path):
        """Makes K's least-squares coefficients on the lattice; False where nothing here can.
        The exact separable solve where it serves (seconds; the same region, size and optimum),
        else resample's general solver (minutes a kernel on the CT head; not in --quick)."""
        if lattice == "cc" and os.access(ls_bench, os.X_OK) and lib.run([ls_bench, "--applies", kernel]).strip() == "true":
            lib.run([ls_bench, a.ct, "--kernel", kernel, "--samples-ratio", str(ratio), "-o", path])
            return "separable"
        if has_ls_filter and not a.quick:
            lib.run([b, "resample", a.ct, "--lattice", lattice, "--samples-ratio", str(ratio), "--filter",
                     "least-squares", "--for", kernel, "--max-iterations", str(a.ls_iterations), "-q", "-o", path])
            return "resample"
        return False

    registry = lib.kernels(b)
    by_name = {k["name"]: k for k in registry}
    scan = json.loads(lib.run([b, "info", a.ct, "--json"]))
    os.makedirs(a.out, exist_ok=True)

    def say(msg):
        if not a.quiet:
            print("scan_filters: " + msg, file=sys.stderr, flush=True)

    rows = []
    with tempfile.TemporaryDirectory() as work:
        for ratio in ratios:
            for lattice in ("bcc", "cc"):
                for flt in ("point", "lowpass"):
                    vol = os.path.join(work, "%s-%s-%g.vdb" % (lattice, flt, ratio))
                    say("resample to %s at %g, --filter %s" % (lattice, ratio, flt))
                    lib.run([b, "resample", a.ct, "--lattice", lattice, "--samples-ratio", str(ratio),
                             "--filter", flt, "-q", "-o", vol])
                    info = json.loads(lib.run([b, "info", vol, "--json"]))
                    for k in registry:
                        if k["lattice"] != lattice:
                            continue
                        src = vol
                        if not k["interpolating"]:
                            src = os.path.join(work, "coefficients.vdb")
                            lib.run([b, "prefilter", vol, "--kernel", k["name"], "-q", "-o", src])
                        cmd = [b, "eval", src, "--kernel", k["name"], "--reference", a.ct, "--json"]
                        if points:
                            cmd += ["--points", str(points)]
                        e = json.loads(lib.run(cmd))
                        e.update(ratio=ratio, filter=flt, samples=info["samples"],
                                 prefiltered=not k["interpolating"])
                        rows.append(e)
                    say("  %d kernels measured" % sum(1 for r in rows if r["ratio"] == ratio
                                                       and r["lattice"] == lattice and r["filter"] == flt))
                say("least squares on %s at %g, every kernel" % (lattice, ratio))
                for k in registry:
                    if k["lattice"] != lattice:
                        continue
                    vol = os.path.join(work, "ls.nrrd" if lattice == "cc" else "ls.vdb")
                    how = least_squares(k["name"], lattice, ratio, vol)
                    if not how:
                        continue
                    info = json.loads(lib.run([b, "info", vol, "--json"]))
                    cmd = [b, "eval", vol, "--kernel", k["name"], "--reference", a.ct, "--json"]
                    if points:
                        cmd += ["--points", str(points)]
                    e = json.loads(lib.run(cmd))
                    e.update(ratio=ratio, filter="least-squares", samples=info["samples"], prefiltered=False, solver=how,
                             ls_iterations=info.get("bccvol:least_squares_iterations", ""),
                             ls_residual=info.get("bccvol:least_squares_residual", ""))
                    rows.append(e)
    lib.write_jsonl(os.path.join(a.out, "scan_filters.jsonl"), rows)

    cell = {(r["kernel"], r["ratio"], r["filter"]): r for r in rows}
    head = ["kernel", "lattice"]
    for ratio in ratios:
        head += ["%g size" % ratio, "%g point" % ratio, "%g lowpass" % ratio, "%g lowpass/point" % ratio,
                 "%g least squares" % ratio, "%g ls/point" % ratio]
    table, csv_rows, losses, ls_losses = [], [], [], []
    for k in registry:
        line = [k["name"] + ("" if k["interpolating"] else " (prefiltered)"), k["lattice"]]
        for ratio in ratios:
            p, l = cell[(k["name"], ratio, "point")], cell[(k["name"], ratio, "lowpass")]
            q = l["l2_mean"] / p["l2_mean"]
            ls = cell.get((k["name"], ratio, "least-squares"))
            line += [p["size"], "%.3f" % p["rmse"], "%.3f" % l["rmse"], "%.4f" % q]
            line += ["%.3f" % ls["rmse"], "%.4f" % (ls["l2_mean"] / p["l2_mean"])] if ls else ["-", "-"]
            if ls and not ls["l2_mean"] < min(p["l2_mean"], l["l2_mean"]):
                ls_losses.append((k["name"], ratio))
            csv_rows.append([k["name"], k["lattice"], ratio, p["size"], p["samples"], p["points"],
                             "%.6g" % p["rmse"], "%.6g" % l["rmse"], "%.6g" % p["l2_mean"], "%.6g" % l["l2_mean"],
                             "%.6g" % p["max_error"], "%.6g" % l["max_error"],
                             "%.6g" % ls["rmse"] if ls else "", "%.6g" % ls["l2_mean"] if ls else "",
                             "%.6g" % ls["max_error"] if ls else ""])
            if q >= 1:
                losses.append((k["name"], ratio, q))
        table.append(line)
    lib.write_csv(os.path.join(a.out, "scan_filters.csv"),
                  ["kernel", "lattice", "ratio", "size", "samples", "points", "rmse_point", "rmse_lowpass",
                   "l2_point", "l2_lowpass", "max_point", "max_lowpass", "rmse_ls", "l2_ls", "max_ls"], csv_rows)

    # BCC/CC at equal RMSE, per filter, from the ratios measured.
    eq_head = ["BCC kernel", "CC kernel", "filter", "CC ratio", "CC RMSE", "BCC/CC samples at equal RMSE"]
    eq, unbracketed = [], []
    for bk in registry:
        if bk["lattice"] != "bcc" or not bk["cc_counterpart"]:
            continue
        ck = by_name[bk["cc_counterpart"]]
        for flt in ("point", "lowpass", "least-squares"):
            if any((n, r, flt) not in cell for n in (bk["name"], ck["name"]) for r in ratios):
                continue
            def curve(name):
                return sorted((cell[(name, r, flt)]["samples"], cell[(name, r, flt)]["rmse"]) for r in ratios)
            found = dict(equal_error_ratio(curve(ck["name"]), curve(bk["name"])))
            for ratio in ratios:
                c = cell[(ck["name"], ratio, flt)]
                q = found.get(c["samples"])
                if q is None:
                    unbracketed.append("%s/%s %s at %g" % (bk["name"], ck["name"], flt, ratio))
                else:
                    eq.append([bk["name"], ck["name"], flt, "%g" % ratio, "%.3f" % c["rmse"], "%.3f" % q])

    n_points = sorted({r["points"] for r in rows})
    md = ["# Point against lowpass (and least squares) on %s" % os.path.basename(a.ct), "",
          "Scan: cc %s (%d samples). Each lattice made by `bccvol resample SCAN --lattice L --samples-ratio R "
          "--filter F` (cc-tricubic, prefiltered: the default), each kernel prefiltered where it does not "
          "interpolate (`bccvol prefilter`, default epsilon), then `bccvol eval --reference SCAN` (default "
          "margin; %s scan points). RMSE in the scan's units; lowpass/point is the ratio of L2 (mu_2 = RMSE^2): "
          "below 1 the low-pass wins." % (scan["size"], scan["samples"],
                                          "all" if not points else "%d seeded" % points), ""]
    md += lib.md_table(head, table)
    md += [""]
    if losses:
        md += ["Lowpass loses (L2 ratio >= 1) in %d of %d cells: %s." % (
            len(losses), len(table) * len(ratios),
            ", ".join("%s at %g (%.4f)" % x for x in losses))]
    else:
        md += ["Lowpass beats point in L2 for every kernel at every ratio measured."]
    n_ls = sum(1 for r in rows if r["filter"] == "least-squares")
    solvers = sorted({r["solver"] for r in rows if r["filter"] == "least-squares"})
    md += ["", "Least squares: %d of %d cells measured (%s)." % (
        n_ls, len(table) * len(ratios), " and ".join(
            {"separable": "the exact separable solve, bccvol-bench-least-squares, on the same size and region",
             "resample": "`resample --filter least-squares`"}[x] for x in solvers) or "none" + (
            "" if has_ls_filter else ": resample has no --filter least-squares here" if not a.quick else ": --quick"))]
    fits = ["%s at %g: %s iterations, normal residual %s" % (r["kernel"], r["ratio"], r["ls_iterations"], r["ls_residual"])
            for r in rows if r["filter"] == "least-squares" and r["solver"] == "resample"]
    if fits:
        md += ["General fits (resample, at most %d iterations; converged is 1e-6): %s." % (a.ls_iterations, "; ".join(fits))]
    if n_ls:
        md += ["Least squares is below both point and lowpass in L2 in every cell measured." if not ls_losses else
               "Least squares is not below both point and lowpass in: %s." % ", ".join(
                   "%s at %g" % x for x in ls_losses)]
    md += ["", "## BCC/CC samples at equal RMSE", "",
           "The BCC sample count at which the BCC kernel's RMSE equals its CC counterpart's at that ratio "
           "(log-log between the BCC ratios measured), over the CC count.", ""]
    md += lib.md_table(eq_head, eq)
    if unbracketed:
        md += ["", "No value where the CC RMSE lies outside the BCC RMSEs measured: %s." % ", ".join(unbracketed)]
    md += ["", "Points per evaluation: %s." % ", ".join(str(n) for n in n_points), ""]
    lib.write_text(os.path.join(a.out, "scan_filters.md"), "\n".join(md))
    say("wrote %s/scan_filters.md" % a.out)


if __name__ == "__main__":
    main()
