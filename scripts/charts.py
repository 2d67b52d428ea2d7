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


# One colour per kernel, told apart at a glance (no two blues), and one marker per form or
# method; the lattice is the line style (BCC solid, CC dashed) or the fill (BCC filled, CC
# hollow). A kernel's colour is fixed by its place among the chart's kernels in name order.
PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
           "#bcbd22", "#7f7f7f", "#000000", "#daa520", "#008080", "#800000", "#000080", "#ff1493",
           "#006400", "#4b0082", "#a0522d", "#00ced1"]
MARKERS = ["o", "s", "^", "v", "D", "P", "X", "<", ">", "*", "h", "p"]


# Every kernel of the run in name order (table4.jsonl has them all; main fills this), so a
# kernel keeps its colour from chart to chart.
KERNEL_ORDER = []


def kernel_colors(kernels):
    kernels = set(kernels)
    order = KERNEL_ORDER + sorted(kernels - set(KERNEL_ORDER))
    return {k: PALETTE[order.index(k) % len(PALETTE)] for k in sorted(kernels)}


def variant_markers(variants):
    return {v: MARKERS[i % len(MARKERS)] for i, v in enumerate(sorted(set(variants)))}


def outside_legend(fig, handles, labels, title=None):
    """The legend right of the axes, never over the data."""
    fig.tight_layout()
    fig.legend(handles, labels, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, title=title,
               title_fontsize=8, frameon=False)


def legend_handles(colors, markers, lattice_by="line"):
    """Handles for the kernels' colours, the variants' markers and the lattice's style."""
    h, l = [], []
    for k, c in colors.items():
        h.append(plt.Line2D([], [], color=c, lw=3))
        l.append(k)
    for v, m in markers.items():
        h.append(plt.Line2D([], [], color="0.3", marker=m, ls="none"))
        l.append(v)
    if lattice_by == "line":
        h += [plt.Line2D([], [], color="0.3", ls="-"), plt.Line2D([], [], color="0.3", ls="--")]
        l += ["BCC (solid)", "CC (dashed)"]
    else:
        h += [plt.Line2D([], [], color="0.3", marker="o", ls="none"),
              plt.Line2D([], [], color="0.3", marker="o", ls="none", markerfacecolor="none")]
        l += ["BCC (filled)", "CC (hollow)"]
    return h, l


def is_prefiltered(r):
    return bool(r.get("prefiltered")) or r.get("coefficients", "samples") != "samples"


def accuracy_chart(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    colors = kernel_colors(r["kernel"] for r in rows)
    variant = {False: "on the samples", True: "prefiltered"}
    markers = variant_markers(variant[is_prefiltered(r)] for r in rows)
    for ax, metric, name in ((axes[0], "l1_mean", "L1 error $\\mu_1$"), (axes[1], "l2_mean", "L2 error $\\mu_2$")):
        series = {}
        for r in rows:
            series.setdefault((r["kernel"], is_prefiltered(r), r["lattice"]), []).append((r["lattice_samples"], r[metric]))
        for (kernel, pre, lattice), pts in sorted(series.items()):
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-" if lattice == "bcc" else "--", color=colors[kernel],
                    marker=markers[variant[pre]], ms=4, lw=1.4)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("samples (CC n$^3$; BCC nx$\\cdot$ny$\\cdot$nz)")
        ax.set_ylabel(name + " on Marschner-Lobb")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Accuracy against sample count (solid: BCC, dashed: CC)")
    outside_legend(fig, *legend_handles(colors, markers), title="kernel (colour), coefficients (marker)")
    save(fig, out, "accuracy")


def pareto(points):
    """Points (cost, error, ...): those no other point beats in both."""
    front = [p for p in points if not any(q[0] <= p[0] and q[1] <= p[1] and q[:2] != p[:2] for q in points)]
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


def label_without_collisions(ax, fig, pts, labels):
    """Labels at points, in order, each placed only where it overlaps no earlier label
    (display pixels), so no text is drawn over another."""
    fig.canvas.draw()
    placed = []
    for (x, y), text in zip(pts, labels):
        px, py = ax.transData.transform((x, y))
        w, h = 5.5 * len(text) + 4, 11
        box = (px + 4, py + 2, px + 4 + w, py + 2 + h)
        if any(box[0] < b[2] and b[0] < box[2] and box[1] < b[3] and b[1] < box[3] for b in placed):
            continue
        placed.append(box)
        ax.annotate(text, (x, y), fontsize=7, xytext=(4, 2), textcoords="offset points")


def speed_accuracy_plot(pts, lattice, xlabel, title, out, name):
    """pts: (cost, error, kernel, variant); lattice: kernel -> cc | bcc. Colour: the
    kernel; marker: the variant (form, method, fetch); fill: the lattice. Only the Pareto
    front is labelled, and only where labels do not collide."""
    fig, ax = plt.subplots(figsize=(9, 6))
    colors = kernel_colors(p[2] for p in pts)
    markers = variant_markers(p[3] for p in pts)
    for c, e, k, v in pts:
        bcc = lattice[k] == "bcc"
        ax.scatter(c, e, s=36, marker=markers[v], edgecolors=colors[k], facecolors=colors[k] if bcc else "none",
                   linewidths=1.3, zorder=3)
    front = pareto(pts)
    ax.plot([p[0] for p in front], [p[1] for p in front], "k:", lw=1, zorder=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("L2 error $\\mu_2$ (Marschner-Lobb; prefiltered where the kernel needs it)")
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(title)
    label_without_collisions(ax, fig, [(p[0], p[1]) for p in front], ["%s %s" % (p[2], p[3]) for p in front])
    h, l = legend_handles(colors, markers, lattice_by="fill")
    h.append(plt.Line2D([], [], color="k", ls=":"))
    l.append("Pareto front (labelled)")
    outside_legend(fig, h, l, title="kernel (colour), variant (marker)")
    save(fig, out, name)


def quasi_errors(t4b, pad):
    """{(kernel, method): L2} of Table 4b's quasi-interpolated runs at the pad."""
    return {(r["run"]["kernel"], r["method"]): r["run"]["l2_mean"] for r in t4b or []
            if r["method"].startswith("quasi:") and int(r["run"]["pad"]) == pad}


def speed_accuracy_cpu(t4, bench, t4b, out):
    err = best_errors(t4, pad=4)
    lattice = {r["kernel"]: r["lattice"] for r in t4}
    # The error does not depend on the form (pp == B to 1e-12); the speed does.
    pts = [(1e9 / eps, err[key.split("/")[0]], key.split("/")[0], key.split("/")[1]) for key, eps in bench.items()
           if "/" in key and key.split("/")[0] in err]
    if not pts:
        print("charts: no kernel has both an error and a speed; speed-accuracy chart skipped", file=sys.stderr)
        return
    # Quasi-interpolated coefficients cost the same per evaluation as the kernel's others.
    for (k, method), e in quasi_errors(t4b, 4).items():
        for form in ("pp", "b"):
            if k + "/" + form in bench and k in lattice:
                pts.append((1e9 / bench[k + "/" + form], e, k, "%s %s" % (form, method)))
    speed_accuracy_plot(pts, lattice, "CPU time per evaluation [ns] (one thread, bccvol-bench)",
                        "Speed against accuracy, CPU (CC 40^3 / BCC 31x31x62)", out, "speed_accuracy_cpu")


def speed_accuracy_render(table3_rows, acc, out):
    err = best_errors(acc)
    lattice = {r["kernel"]: r["lattice"] for r in acc}
    rows = [r for r in table3_rows if r.get("dataset", "ml") == "ml" and r["kernel"] in err and float(r["ours_fps"]) > 0]
    pts = [(1000.0 / float(r["ours_fps"]), err[r["kernel"]], r["kernel"], "%s %s" % (r["form"], r["fetch"])) for r in rows]
    if not pts:
        print("charts: no Table 3 row has an error; render speed-accuracy chart skipped", file=sys.stderr)
        return
    renderer = table3_rows[0].get("gl_renderer", "?")
    speed_accuracy_plot(pts, lattice, "render time per frame [ms] (%s, %s, scripts/table3.sh)" % (table3_rows[0].get("size", "?"), renderer),
                        "Speed against accuracy, ray casting (CC 40^3 / BCC 28x28x56)", out, "speed_accuracy_render")


def scaling_chart(rows, out):
    fig, ax = plt.subplots(figsize=(8, 6))
    steps = ("resample", "prefilter", "eval", "render")
    colors = {s: PALETTE[i] for i, s in enumerate(steps)}
    h, l = [], []
    for step in steps:
        for lat, style in (("bcc", "-"), ("cc", "--")):
            pts = sorted((r["samples"], r["seconds"]) for r in rows if r["step"] == step and r["lattice"] == lat and r["seconds"] > 0)
            if len(pts) < 2:
                continue
            slope, _ = lib.fit_loglog(pts)
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=colors[step], marker="o", ms=3)
            h.append(line)
            l.append("%s %s (a = %.2f)" % (step, lat.upper(), slope))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("samples")
    ax.set_ylabel("time [s]")
    ax.grid(True, which="both", alpha=0.3)
    outside_legend(fig, h, l, title="step (colour), BCC solid, CC dashed")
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
    colors = kernel_colors(kernels)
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
            bottom.plot(xs, [gain[x] for x in xs], "-", color=colors[k], marker="o", ms=3)
        for ax in (top, bottom):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.3)
        top.set_title("%s sweep%s" % (name, " (dotted: lambda 0)" if name == "lambda" else " (lambda 0)"))
        top.set_ylabel("L2 error $\\mu_2$ against the clean ML")
        bottom.set_ylabel("prefilter noise gain ||c|| / ||f||")
        bottom.set_xlabel(name)
    # One legend for all four panels: colour is the kernel, line style the noise level.
    h = [plt.Line2D([], [], color=colors[k], lw=3) for k in kernels]
    l = list(kernels)
    h += [plt.Line2D([], [], color="0.3", ls=styles[i % len(styles)]) for i in range(len(sigmas))]
    l += ["noise sigma %g (top row)" % s for s in sigmas]
    fig.suptitle("Where prefiltering stops paying: L2 error and prefilter noise gain (ML, pad 4)")
    outside_legend(fig, h, l, title="kernel (colour), noise (line style)")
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
    t4 = os.path.join(a.results, "table4.jsonl")
    if os.path.exists(t4):
        KERNEL_ORDER.extend(sorted({r["kernel"] for r in lib.read_jsonl(t4)}))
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
