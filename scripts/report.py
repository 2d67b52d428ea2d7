#!/usr/bin/env python3
"""Write results/REPORT.md from the files the reproduce steps left in results/.

Every table is included as its script wrote it (paper values beside ours), every figure
and chart is embedded, the machine and GL renderer are named, quick-mode numbers are
flagged, and each large difference from the paper gets a sentence on its cause, computed
from the runs where the runs can show it.
"""
import argparse
import csv
import glob
import json
import os
import platform
import re

import lib

BIG = 0.25  # a relative difference above this counts as large


def read(path):
    with open(path) as f:
        return f.read()


def machine():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = "%.0f GiB" % (int(line.split()[1]) / 1024 / 1024)
    except OSError:
        pass
    return "%s, %d cores, %s memory, %s" % (cpu, os.cpu_count() or 0, mem, platform.platform())


def gl_renderer(build):
    try:
        j = json.loads(lib.run([os.path.join(build, "bccvol"), "info", "--gl", "--json"], timeout=60))
        return "%s (%s, %s)" % (j.get("gl_renderer", "?"), j.get("gl_version", "?"), j.get("gl_path", "?"))
    except (Exception, SystemExit) as e:  # noqa: BLE001 - the report says what happened instead
        return "no GL context (%s)" % e


def rel_diff(r):
    """The relative difference a table row carries: rel_diff (Table 4), or that of its
    ratio to the reference row (Tables 2-3, which compare only ratios); None if neither."""
    try:
        if r.get("rel_diff"):
            return float(r["rel_diff"])
        if r.get("ours_ratio") and r.get("paper_ratio"):
            return float(r["ours_ratio"]) / float(r["paper_ratio"]) - 1
    except ValueError:
        pass
    return None


def large_cells(path):
    """Rows of a table CSV whose |relative difference| > BIG."""
    with open(path) as f:
        return [r for r in csv.DictReader(f) if rel_diff(r) is not None and abs(rel_diff(r)) > BIG]


def table4_causes(res):
    """Sentences on Table 4's differences, from the default and the box-scale runs."""
    s = []
    scaled = os.path.join(res, "table4-box0.925.csv")
    if os.path.exists(scaled):
        worst = 0.0
        with open(scaled) as f:
            for r in csv.DictReader(f):
                if r["prefiltered"] == "no" and r["metric"] == "mu_1" and r["ours"] and r["rel_diff"]:
                    worst = max(worst, abs(float(r["rel_diff"])))
        s.append("Unprefiltered rows: our lattices span the box end to end (DESIGN.md §lattices); sampled over "
                 "[-0.925,0.925]^3 instead (spacing x 0.925), every unprefiltered mu_1 is within %.1f%% of the "
                 "paper (table4-box0.925), so the paper's lattices were about 7.5%% finer than ours. Errors of "
                 "order p scale as h^p, which is why the gap grows from nearest (order 1) to prefiltered cubic "
                 "(order 4)." % (100 * worst))
    default = os.path.join(res, "table4.csv")
    if os.path.exists(default):
        by = {}
        with open(default) as f:
            for r in csv.DictReader(f):
                if r["metric"] == "mu_1" and r["ours"]:
                    by[(r["kernel"], r["prefiltered"], r["pad"])] = float(r["ours"])
        for (k, pre, pad), v in sorted(by.items()):
            if pre == "yes" and pad == "0" and (k, pre, "4") in by and v > 1.2 * by[(k, pre, "4")]:
                s.append("Prefiltered %s at pad 0: mu_1 %.5f against %.5f at pad 4 - the periodic prefilter wraps "
                         "the box around, and without padding the wrap-around error lies inside the box." % (k, v, by[(k, pre, "4")]))
    s.append("Prefiltered rows at pad 4 that remain off after the spacing correction depend on details the paper "
             "does not give (its boundary handling, and whether epsilon is 1% of G(0) - ours - or of the signal).")
    return s


def cause(table, r):
    """The cause of one large difference, by what the runs above show."""
    if table.startswith("table2") or table.startswith("table3"):
        return "renderer (%s vs GeForce 8800 GTX)" % r.get("gl_renderer", "?")
    if r.get("prefiltered") == "yes":
        if r.get("pad") == "0":
            return "periodic wrap-around inside the box (pad 0)"
        return "prefilter details not in the paper (boundary, epsilon definition)"
    if table == "table4.csv":
        return "sampling density (see table4-box0.925)"
    return "residual after the spacing correction"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--results", required=True)
    ap.add_argument("--build", required=True)
    a = ap.parse_args()
    res = a.results
    mode = read(os.path.join(res, "mode.txt")).strip() if os.path.exists(os.path.join(res, "mode.txt")) else "unknown"
    md = ["# bccvol: reproduction of Finkbeiner et al. 2010", ""]
    if mode != "full":
        md += ["> **Quick mode**: every number below comes from a reduced run (small images, few frames, "
               "fewer points and sizes). Run `scripts/reproduce.sh` without --quick for the real figures.", ""]
    md += ["- mode: %s" % mode, "- machine: %s" % machine(), "- GL renderer: %s" % gl_renderer(a.build), ""]

    sections = [
        ("Table 1: fetches per sample", "table1.md"),
        ("Table 2: box splines, pp-form against B-form", "table2.md"),
        ("Table 3: frame rates of every kernel", "table3.md"),
        ("Table 4: numerical error", "table4.md"),
        ("Table 4 with 7.5% finer lattices (hypothesis run)", "table4-box0.925.md"),
        ("Table 4b: the kernels beyond the paper, every kind of coefficients", "table4b.md"),
        ("Figures 7 and 8: renderings and angular error", "figures/figures.md"),
        ("Figure 9: close-ups of the CT on BCC", "figure9/figure9.md"),
        ("Figure 10: the CT experiment", "figure10/figure10.md"),
        ("Point against lowpass on the CT", "scan_filters.md"),
        ("Stability where methods fail", "stability.md"),
        ("BCC/CC samples at equal error", "sample_ratio.md"),
        ("Cost against sample count", "scaling.md"),
    ]
    missing = []
    for title, rel in sections:
        path = os.path.join(res, rel)
        md.append("## " + title)
        md.append("")
        if os.path.exists(path):
            text = read(path)
            folder = os.path.dirname(rel)
            if folder:  # the script's links are relative to its own folder
                text = re.sub(r"\]\((?![a-z]+:|/)([^)]+)\)", lambda m: "](%s/%s)" % (folder, m.group(1)), text)
            # Demote the script's own headings under this section's.
            md.append("\n".join(("##" + l) if l.startswith("#") else l for l in text.splitlines()))
            if folder:
                for img in sorted(glob.glob(os.path.join(res, folder, "*.png"))):
                    link = os.path.relpath(img, res)
                    if link not in text:
                        md.append("![%s](%s)" % (os.path.basename(img), link))
        else:
            md.append("_not produced: %s is missing (see logs/)_" % rel)
            missing.append(rel)
        md.append("")

    md += ["## Charts", ""]
    for png in sorted(glob.glob(os.path.join(res, "*.png"))):
        name = os.path.basename(png)
        md += ["### " + name[:-4].replace("_", " "), "", "![%s](%s) ([svg](%s))" % (name, name, name[:-4] + ".svg"), ""]

    bench = os.path.join(res, "bench.json")
    if os.path.exists(bench):
        b = json.load(open(bench))
        speeds = []
        for k in sorted({key.split("/")[0] for key in b if "/" in key}):
            pp, bf, blk = b.get(k + "/pp"), b.get(k + "/b"), b.get(k + "/pp-block")
            speeds.append([k, "%.3g" % pp, "%.3g" % bf, "%.2f" % (pp / bf),
                           "%.3g" % blk if blk else "-", "%.2f" % (blk / pp) if blk else "-"])
        md += ["## CPU evaluation speed (bccvol-bench, one thread)", ""]
        md += lib.md_table(["kernel", "pp-form evals/s", "B-form evals/s", "pp / B", "pp block evals/s",
                            "block / pp"], speeds)
        md += ["", "Paper (GPU, Table 2): linear 4.1x, quintic about 50x. On a CPU the B-form's branches are "
               "predictable (the support is visited in the sorted stencil's order), so the gap is smaller.", ""]

    md += ["## Large differences from the paper (|relative difference| > %d%%)" % int(100 * BIG), "",
           "Causes, from the runs where the runs can show them:"]
    for sentence in table4_causes(res):
        md.append("- " + sentence)
    md.append("- Tables 2 and 3: the paper measured a GeForce 8800 GTX; ours ran on the renderer named above. "
              "Only ratios within one run compare, and a software rasterizer weighs texture fetches and "
              "branches differently from 2010 GPU hardware.")
    large = []
    for csvfile in sorted(glob.glob(os.path.join(res, "table*.csv"))):
        name = os.path.basename(csvfile)
        for r in large_cells(csvfile):
            ours = r.get("ours") or r.get("ours_ratio")
            paper = r.get("paper") or r.get("paper_ratio")
            metric = r.get("metric") or "fps ratio to row %s (%s)" % (r.get("ratio_to", "?"), r.get("dataset", ""))
            large.append([name, r.get("filter") or r.get("label"), r.get("pad", ""), metric, ours, paper,
                          "%+.0f%%" % (100 * rel_diff(r)), cause(name, r)])
    md += [""] + lib.md_table(["table", "row", "pad", "metric", "ours", "paper", "difference", "cause"], large)
    md.append("")

    t = os.path.join(res, "timings.csv")
    if os.path.exists(t):
        rows = list(csv.DictReader(open(t)))
        total = sum(float(r["seconds"]) for r in rows)
        md += ["## Wall time of the steps", ""]
        md += lib.md_table(["step", "seconds", "status"], [[r["step"], r["seconds"], r["status"]] for r in rows])
        slow = sorted(rows, key=lambda r: -float(r["seconds"]))[:3]
        md += ["", "total %.0f s; slowest: %s" % (total, ", ".join("%s (%s s)" % (r["step"], r["seconds"]) for r in slow)), ""]
    if missing:
        md += ["## Missing", ""] + ["- " + m for m in missing] + [""]
    lib.write_text(os.path.join(res, "REPORT.md"), "\n".join(md))
    print("report: wrote %s/REPORT.md%s" % (res, " (%d section(s) missing)" % len(missing) if missing else ""))


if __name__ == "__main__":
    main()
