#!/usr/bin/env python3
"""Charts from the result files (PNG and SVG, matplotlib from Debian's python3-matplotlib).

- accuracy.png: L1 and L2 error against sample count, one line per lattice/kernel (sweep.jsonl)
- speed_accuracy_cpu.png: L2 error against CPU ns per evaluation, one point per kernel and
  form, Pareto front drawn (table4.jsonl for the error, bench.json for the speed), and one
  more per quasi-interpolation filter where table4b.jsonl has its runs (same cost, other
  coefficients)
- speed_accuracy_render.png: L2 error against render ms/frame per Table 3 row (table3.csv,
  render_accuracy.jsonl)
- scaling.png: resample, prefilter, eval and render time against sample count, log-log, with
  the fitted exponent (scaling.jsonl from scripts/scaling.py)
- stability.png: L2 error and prefilter noise gain against epsilon and lambda, one line per
  kernel and noise level (stability.jsonl from scripts/stability.sh)
A chart whose input file is missing is skipped with a message, never drawn from guesses.
--check exits 0 when this python3 has matplotlib, 1 when not (for the shell scripts).
"""
import argparse
import csv
import json
import os
import sys

import lib

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None


def save(fig, out, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, "%s.%s" % (name, ext)), dpi=120, bbox_inches="tight")
    plt.close(fig)
    print("charts: wrote %s/%s.png and .svg" % (out, name))


def label_of(r):
    return "%s%s" % (r["kernel"], " (prefiltered)" if r.get("prefiltered") or r.get("coefficients", "samples") != "samples" else "")


def accuracy_chart(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    lattice = {label_of(r): r["lattice"] for r in rows}
    for ax, metric, name in ((axes[0], "l1_mean", "L1 error $\\mu_1$"), (axes[1], "l2_mean", "L2 error $\\mu_2$")):
        series = {}
        for r in rows:
            series.setdefault(label_of(r), []).append((r["lattice_samples"], r[metric]))
        for lab, pts in sorted(series.items()):
            pts.sort()
            style = "-" if lattice[lab] == "bcc" else "--"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, marker="o", ms=3, label=lab)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("samples (CC n$^3$; BCC nx$\\cdot$ny$\\cdot$nz)")
        ax.set_ylabel(name + " on Marschner-Lobb")
        ax.grid(True, which="both", alpha=0.3)
    axes[1].legend(fontsize=8, loc="lower left")
    fig.suptitle("Accuracy against sample count (solid: BCC, dashed: CC)")
    save(fig, out, "accuracy")


def pareto(points):
    """Points (cost, error, label): those no other point beats in both."""
    front = [p for p in points if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in points)]
    return sorted(front)


def best_errors(runs, pad=None):
    """L2 per kernel from eval runs: the kernel's own prefiltered coefficients where a run
    has them (the best reconstruction it offers), else the samples."""
    err = {}
    for r in runs:
        if pad is not None and int(r["pad"]) != pad:
            continue
        own = r.get("coefficients") == r["kernel"]
        if own or r["kernel"] not in err:
            err[r["kernel"]] = r["l2_mean"]
    return err


def speed_accuracy_plot(pts, lattice, xlabel, title, out, name):
    """pts: (cost, error, label); lattice: label -> cc | bcc (the marker); one marker per
    point, labelled, and the Pareto front."""
    fig, ax = plt.subplots(figsize=(9, 6))
    colors = plt.get_cmap("tab20")
    for i, (c, e, lab) in enumerate(sorted(pts, key=lambda p: p[2])):
        ax.scatter(c, e, color=colors(i % 20), marker="o" if lattice[lab] == "bcc" else "s", label=lab)
        ax.annotate(lab, (c, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
    front = pareto(pts)
    ax.plot([p[0] for p in front], [p[1] for p in front], "k:", label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("L2 error $\\mu_2$ (Marschner-Lobb; prefiltered where the kernel needs it)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title)
    save(fig, out, name)


def quasi_errors(t4b, pad):
    """{(kernel, method): L2} of Table 4b's quasi-interpolated runs at the pad."""
    return {(r["run"]["kernel"], r["method"]): r["run"]["l2_mean"] for r in t4b or []
            if r["method"].startswith("quasi:") and int(r["run"]["pad"]) == pad}


def speed_accuracy_cpu(t4, bench, t4b, out):
    err = best_errors(t4, pad=4)
    kernel_lattice = {r["kernel"]: r["lattice"] for r in t4}
    # The error does not depend on the form (pp == B to 1e-12); the speed does.
    pts = [(1e9 / eps, err[key.split("/")[0]], key.replace("/", " ")) for key, eps in bench.items()
           if "/" in key and key.split("/")[0] in err]
    if not pts:
        print("charts: no kernel has both an error and a speed; speed-accuracy chart skipped", file=sys.stderr)
        return
    lattice = {key.replace("/", " "): kernel_lattice[key.split("/")[0]] for key in bench if "/" in key and key.split("/")[0] in err}
    # Quasi-interpolated coefficients cost the same per evaluation as the kernel's others.
    for (k, method), e in quasi_errors(t4b, 4).items():
        for form in ("pp", "b"):
            if k + "/" + form in bench and k in kernel_lattice:
                label = "%s %s %s" % (k, form, method)
                pts.append((1e9 / bench[k + "/" + form], e, label))
                lattice[label] = kernel_lattice[k]
    speed_accuracy_plot(pts, lattice, "CPU time per evaluation [ns] (one thread, bccvol-bench)",
                        "Speed against accuracy, CPU (CC 40^3 / BCC 31x31x62)", out, "speed_accuracy_cpu")


def speed_accuracy_render(table3_rows, acc, out):
    err = best_errors(acc)
    kernel_lattice = {r["kernel"]: r["lattice"] for r in acc}
    rows = [r for r in table3_rows if r.get("dataset", "ml") == "ml" and r["kernel"] in err and float(r["ours_fps"]) > 0]
    pts = [(1000.0 / float(r["ours_fps"]), err[r["kernel"]], "%s %s %s" % (r["kernel"], r["form"], r["fetch"])) for r in rows]
    if not pts:
        print("charts: no Table 3 row has an error; render speed-accuracy chart skipped", file=sys.stderr)
        return
    lattice = {"%s %s %s" % (r["kernel"], r["form"], r["fetch"]): kernel_lattice[r["kernel"]] for r in rows}
    renderer = table3_rows[0].get("gl_renderer", "?")
    speed_accuracy_plot(pts, lattice, "render time per frame [ms] (%s, %s, scripts/table3.sh)" % (table3_rows[0].get("size", "?"), renderer),
                        "Speed against accuracy, ray casting (CC 40^3 / BCC 28x28x56)", out, "speed_accuracy_render")


def scaling_chart(rows, out):
    fig, ax = plt.subplots(figsize=(8, 6))
    for step in ("resample", "prefilter", "eval", "render"):
        for lat, style in (("cc", "--"), ("bcc", "-")):
            pts = sorted((r["samples"], r["seconds"]) for r in rows if r["step"] == step and r["lattice"] == lat and r["seconds"] > 0)
            if len(pts) < 2:
                continue
            slope, _ = lib.fit_loglog(pts)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, marker="o", ms=3,
                    label="%s %s (a = %.2f)" % (step, lat, slope))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("samples")
    ax.set_ylabel("time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Cost scaling, t = c n^a (solid: BCC, dashed: CC)")
    save(fig, out, "scaling")


def stability_chart(rows, out):
    sw = [r for r in rows if r.get("section") == "sweep" and r["sweep"] in ("epsilon", "lambda")]
    if not sw:
        print("charts: stability.jsonl has no epsilon/lambda sweep; stability chart skipped", file=sys.stderr)
        return
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), sharex="col")
    kernels = list(dict.fromkeys(r["eval"]["kernel"] for r in sw))
    sigmas = sorted({r["sigma"] for r in sw})
    colors = {k: plt.get_cmap("tab10")(i) for i, k in enumerate(kernels)}
    styles = ["-", "--", "-.", ":"]
    for col, name in enumerate(("epsilon", "lambda")):
        top, bottom = axes[0][col], axes[1][col]
        for k in kernels:
            rs = [r for r in sw if r["sweep"] == name and r["eval"]["kernel"] == k]
            # lambda 0 has no place on a log axis: drawn as a dotted level in the error panel.
            xs = sorted({r["report"][name] for r in rs if r["report"][name] > 0})
            if not xs:
                continue
            for i, s in enumerate(sigmas):
                at = {r["report"][name]: r["eval"]["l2_mean"] for r in rs if r["sigma"] == s}
                top.plot(xs, [at[x] for x in xs], styles[i % len(styles)], color=colors[k], marker="o", ms=3)
                if 0 in at:
                    top.axhline(at[0], color=colors[k], lw=0.6, ls=":", alpha=0.7)
            gain = {r["report"][name]: r["report"]["noise_gain"] for r in rs}
            bottom.plot(xs, [gain[x] for x in xs], "-", color=colors[k], marker="o", ms=3, label=k)
        for ax in (top, bottom):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.3)
        top.set_title("%s sweep%s" % (name, " (dotted: lambda 0)" if name == "lambda" else " (lambda 0)"))
        top.set_ylabel("L2 error $\\mu_2$ against the clean ML")
        bottom.set_ylabel("prefilter noise gain ||c|| / ||f||")
        bottom.set_xlabel(name)
        # Colour is the kernel (legend below), line style the noise level (legend above).
        top.legend([plt.Line2D([], [], color="k", ls=styles[i % len(styles)]) for i in range(len(sigmas))],
                   ["noise sigma %g" % s for s in sigmas], fontsize=7, loc="upper left")
        bottom.legend(fontsize=7)
    fig.suptitle("Where prefiltering stops paying: L2 error and prefilter noise gain (ML, pad 4)")
    save(fig, out, "stability")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def read_json(path):
    with open(path) as f:
        return json.load(f)


# name: (its input files and how each is read, the chart, the script that writes the inputs);
# a name ending in '?' is optional: the chart gets None when it is missing.
CHARTS = {
    "accuracy": ([("sweep.jsonl", lib.read_jsonl)], accuracy_chart, "scripts/sweep_accuracy.py"),
    "speed_accuracy_cpu": ([("table4.jsonl", lib.read_jsonl), ("bench.json", read_json), ("table4b.jsonl?", lib.read_jsonl)],
                           speed_accuracy_cpu, "scripts/table4.sh and bccvol-bench --json-out"),
    "speed_accuracy_render": ([("table3.csv", read_csv), ("render_accuracy.jsonl", lib.read_jsonl)],
                              speed_accuracy_render, "scripts/table3.sh and scripts/render_accuracy.py"),
    "scaling": ([("scaling.jsonl", lib.read_jsonl)], scaling_chart, "scripts/scaling.py"),
    "stability": ([("stability.jsonl", lib.read_jsonl)], stability_chart, "scripts/stability.sh"),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--results", default=os.path.join(os.path.dirname(__file__), "..", "results"))
    ap.add_argument("--only", choices=list(CHARTS), help="draw this chart alone")
    ap.add_argument("--check", action="store_true", help="exit 0 if matplotlib is there, 1 if not")
    a = ap.parse_args()
    if a.check or plt is None:
        if plt is None:
            print("charts: python3-matplotlib missing for %s (make deps installs it)" % sys.executable, file=sys.stderr)
        return 0 if plt else 1
    for name, (inputs, chart, source) in CHARTS.items():
        if a.only not in (None, name):
            continue
        paths = [os.path.join(a.results, f.rstrip("?")) for f, _ in inputs]
        missing = [f for (f, _), p in zip(inputs, paths) if not f.endswith("?") and not os.path.exists(p)]
        if missing:
            print("charts: %s missing in %s; %s chart skipped (run %s)" % (" and ".join(missing), a.results, name, source),
                  file=sys.stderr)
            continue
        chart(*[read(p) if os.path.exists(p) else None for (_, read), p in zip(inputs, paths)], a.results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
