#!/usr/bin/env python3
"""Format Table 4 from bccvol eval --json runs: ours | paper | relative difference.

Every number in the 'ours' column is read from the runs file; the paper column comes
from paper/table4.csv only. A row without a run says so instead of showing a number. A
registry kernel the paper lacks gets rows (on the samples, and prefiltered where it needs
a prefilter) with an empty paper column.
"""
import argparse
import os
import sys

import lib

METRICS = [("l1_mean", "mu_1"), ("l1_std", "sqrt(sigma_1)"), ("l2_mean", "mu_2"), ("l2_std", "sqrt(sigma_2)")]


def find_run(runs, kernel, prefiltered, pad):
    for r in runs:
        pre = r.get("coefficients", "samples") != "samples"
        if r["kernel"] == kernel and pre == prefiltered and int(r["pad"]) == pad:
            return r
    return None


def rel(ours, paper):
    return (ours - paper) / paper


def unlisted_rows(paper, registry):
    """Rows in the paper's layout, paper values empty, for the registry kernels the paper
    lacks: BCC first, as the paper; on the samples, then prefiltered where needed."""
    listed = {p["kernel"] for p in paper}
    rows = []
    for lattice in ("bcc", "cc"):
        for k in registry:
            if k["lattice"] != lattice or k["name"] in listed:
                continue
            for pre in ("no",) if k["interpolating"] else ("no", "yes"):
                rows.append(dict({key: "" for key, _ in METRICS}, row="", group="Not in the paper",
                                 label=k["description"] + (" (prefiltering)" if pre == "yes" else ""),
                                 kernel=k["name"], prefiltered=pre))
    return rows


def cells(r, p, text):
    """The metric cells of a row with a run: ours | paper | difference (text), or
    ours / paper / difference (Markdown); '-' where the paper has no value."""
    out = []
    for key, _ in METRICS:
        ours = float(r[key])
        if p[key] == "":
            out.append(("  %.6f|-|-" if text else "%.6f / - / -") % ours)
        elif text:
            out.append("  %.6f|%.6f|%+6.1f%%" % (ours, float(p[key]), 100 * rel(ours, float(p[key]))))
        else:
            out.append("%.6f / %s / %+.1f%%" % (ours, p[key], 100 * rel(ours, float(p[key]))))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--paper", required=True)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--bccvol", required=True, help="the binary whose registry names the kernels")
    ap.add_argument("--name", default="table4", help="base name of the written files")
    ap.add_argument("--box-scale", default="1", help="the lattices' box was [-S,S]^3")
    a = ap.parse_args()
    paper = lib.read_paper(a.paper)
    runs = lib.read_jsonl(a.runs)
    if not runs:
        sys.exit("format_table4.py: expected eval runs in %s, found none" % a.runs)
    pads = sorted({int(r["pad"]) for r in runs})
    samples = runs[0]["samples"]
    seed = runs[0]["seed"]
    table = paper + unlisted_rows(paper, lib.kernels(a.bccvol))

    rows = []  # (table row, pad, run or None)
    for p in table:
        for pad in pads:
            rows.append((p, pad, find_run(runs, p["kernel"], p["prefiltered"] == "yes", pad)))
    # Runs of a paper kernel that have no paper row (e.g. BCC B-splines without prefilter):
    # shown as extras.
    extras = [r for r in runs
              if not any(p["kernel"] == r["kernel"] and (p["prefiltered"] == "yes") == (r.get("coefficients", "samples") != "samples")
                         for p in table)]

    title = ("Table 4 - Marschner-Lobb, CC 40^3 and BCC 31x31x62, N = %d random points (seed %d).\n"
             "Each cell: ours | paper | (ours - paper) / paper." % (samples, seed))
    if a.box_scale != "1":
        title += ("\nHypothesis run: lattices over [-%s,%s]^3 (spacing x %s), errors still over [-1,1]^3."
                  % (a.box_scale, a.box_scale, a.box_scale))
    lines = [title, ""]
    w = max([34] + [len(p["label"]) + 3 for p in table])  # the filter column
    head = "%-*s %-5s" % (w, "filter", "pad") + "".join("  %-27s" % m[1] for m in METRICS)
    lines += [head, "-" * len(head)]
    group = None
    csv_rows = []
    for p, pad, r in rows:
        if p["group"] != group:
            group = p["group"]
            lines.append(group)
        label = "  " + p["label"]
        if r is None:
            lines.append("%-*s %-5d  %s" % (w, label, pad, "missing: no run in " + os.path.basename(a.runs)))
            for key, name in METRICS:
                csv_rows.append([p["row"], p["group"], p["label"], p["kernel"], p["prefiltered"], pad, name, "", p[key], ""])
            continue
        for key, name in METRICS:
            ours = float(r[key])
            csv_rows.append([p["row"], p["group"], p["label"], p["kernel"], p["prefiltered"], pad, name, "%.9g" % ours,
                             p[key], "%.6f" % rel(ours, float(p[key])) if p[key] != "" else ""])
        lines.append("%-*s %-5d" % (w, label, pad) + "".join("%-29s" % c for c in cells(r, p, True)))
    if extras:
        lines.append("Not in the paper's table (the paper lists these prefiltered only)")
        for r in extras:
            cols = "".join("  %.6f%-20s" % (float(r[k]), "") for k, _ in METRICS)
            lines.append("%-*s %-5d" % (w, "  %s, no prefilter" % r["kernel"], int(r["pad"])) + cols)

    # What padding changes: the boundary effect of clamp-to-edge.
    if len(pads) > 1 and 0 in pads:
        lines += ["", "Boundary effect: change of mu_1 from pad 0 to pad %d (clamp-to-edge vs true samples outside the box)" % pads[-1]]
        closer = {0: 0, pads[-1]: 0}
        for p in paper:
            r0 = find_run(runs, p["kernel"], p["prefiltered"] == "yes", 0)
            r4 = find_run(runs, p["kernel"], p["prefiltered"] == "yes", pads[-1])
            if not (r0 and r4):
                continue
            d = rel(float(r4["l1_mean"]), float(r0["l1_mean"]))
            pv = float(p["l1_mean"])
            e0, e4 = abs(float(r0["l1_mean"]) - pv), abs(float(r4["l1_mean"]) - pv)
            if e0 == e4:
                verdict = "no boundary effect: the support never leaves the stored samples"
            else:
                near = 0 if e0 < e4 else pads[-1]
                closer[near] += 1
                verdict = "nearer the paper: pad %d" % near
            lines.append("  %-28s mu_1 %.6f -> %.6f (%+.2f%%); %s"
                         % (p["kernel"], float(r0["l1_mean"]), float(r4["l1_mean"]), 100 * d, verdict))
        lines.append("  Without padding, a point within the kernel's support of a box face reconstructs from\n"
                     "  repeated edge samples instead of the function outside the box; with --pad the samples\n"
                     "  there are the function itself, so pad %d measures the kernel alone (the quantity the\n"
                     "  paper's Table 4 describes). Rows nearer the paper: pad 0: %d, pad %d: %d."
                     % (pads[-1], closer[0], pads[-1], closer[pads[-1]]))
    lib.print_text("\n".join(lines))

    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.out, a.name)
    lib.write_csv(base + ".csv", ["row", "group", "filter", "kernel", "prefiltered", "pad", "metric", "ours", "paper", "rel_diff"],
                  csv_rows)
    md = ["# Table 4: numerical error on Marschner-Lobb", "", title.replace("\n", " "), ""]
    for pad in pads:
        md += ["## pad %d" % pad, "", "| filter | " + " | ".join(m[1] + " ours / paper / diff" for m in METRICS) + " |",
               "|---|" + "---|" * len(METRICS)]
        for p, pp, r in rows:
            if pp != pad:
                continue
            name = "%s: %s" % (p["group"], p["label"])
            if r is None:
                md.append("| %s | missing: no run |%s" % (name, " |" * (len(METRICS) - 1)))
                continue
            md.append("| %s | " % name + " | ".join(cells(r, p, False)) + " |")
        md.append("")
    if len(pads) > 1:
        md += ["## Boundary effect", "", "```", "\n".join(lines[lines.index("") + 1:]).split("Boundary effect", 1)[-1], "```", ""]
    lib.write_text(base + ".md", "\n".join(md))
    print("\nwrote %s.md, %s.csv, %s.jsonl" % (base, base, base))


if __name__ == "__main__":
    main()
