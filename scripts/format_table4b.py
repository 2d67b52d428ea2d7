#!/usr/bin/env python3
"""Format Table 4b from scripts/table4b.sh's runs: Table 4's error measures for every
registry kernel and every kind of coefficients it has (the samples; the exact prefilter
where it does not interpolate; quasi-interpolation with each of its quasi_filters), the
kernels the paper lacks first, then the paper's from the same run.

The rows expected are the registry's (`bccvol kernels --json`); every number is read from
the runs file, and how the coefficients were made (method, epsilon, noise gain) from the
coefficient file's own metadata as the run recorded it. A row without a run says so.
"""
import argparse
import os
import sys

import lib

METRICS = [("l1_mean", "mu_1"), ("l1_std", "sqrt(sigma_1)"), ("l2_mean", "mu_2"), ("l2_std", "sqrt(sigma_2)")]
NEW, PAPER = "Not in the paper", "In the paper (same run)"


def expected_rows(registry, paper_kernels):
    """(group, kernel dict, method) in table order: the kernels the paper lacks, then the
    paper's; BCC before CC within each; per kernel the samples, the exact prefilter where it
    needs one, then each quasi filter."""
    rows = []
    for group in (NEW, PAPER):
        for lattice in ("bcc", "cc"):
            for k in registry:
                if k["lattice"] != lattice or (k["name"] in paper_kernels) != (group == PAPER):
                    continue
                methods = ["samples"] + ([] if k["interpolating"] else ["fft"])
                methods += ["quasi:" + f for f in k["quasi_filters"].split(",") if f]
                rows += [(group, k, m) for m in methods]
    return rows


def method_label(method, info):
    if method == "samples":
        return "samples"
    if method == "fft":
        eps = float(info.get("bccvol:epsilon", "0"))
        return "prefiltered" + (" (epsilon %g)" % eps if eps else "")
    return "quasi-interpolated (%s)" % method.split(":", 1)[1]


def check_run(line, method):
    """The coefficient file must say it holds what the row claims."""
    info, run = line["info"], line["run"]
    if method == "samples":
        ok = info["coefficients"] == "samples"
    else:
        ok = info["coefficients"] == run["kernel"] and info.get("bccvol:prefilter_method") == method
    if not ok:
        sys.exit("format_table4b.py: the %s run of %s (pad %s) has coefficients '%s' made by '%s'"
                 % (method, run["kernel"], run["pad"], info["coefficients"], info.get("bccvol:prefilter_method", "-")))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--paper", required=True, help="paper/table4.csv: which kernels the paper has")
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--bccvol", required=True, help="the binary whose registry names the kernels")
    a = ap.parse_args()
    paper_kernels = {p["kernel"] for p in lib.read_paper(a.paper)}
    registry = lib.kernels(a.bccvol)
    lines_in = lib.read_jsonl(a.runs)
    if not lines_in:
        sys.exit("format_table4b.py: expected eval runs in %s, found none" % a.runs)
    by = {}
    for line in lines_in:
        r = line["run"]
        check_run(line, line["method"])
        by[(r["kernel"], line["method"], int(r["pad"]))] = line
    pads = sorted({p for _, _, p in by})
    first = lines_in[0]["run"]
    sizes = {}
    for line in lines_in:
        sizes[line["run"]["lattice"]] = line["run"]["size"]
    title = ("Table 4b - Marschner-Lobb, CC %s and BCC %s, N = %d random points (seed %d): every kernel with "
             "every kind of coefficients the registry gives it.\nsamples: reconstructed as sampled; prefiltered: "
             "bccvol prefilter's exact generalized interpolation (the registry's default epsilon where the kernel's "
             "spectrum has a zero); quasi-interpolated: prefilter --method quasi with the named filter."
             % (sizes.get("cc", "?"), sizes.get("bcc", "?"), first["samples"], first["seed"]))
    table = expected_rows(registry, paper_kernels)
    known = {(k["name"], m) for _, k, m in table}
    extras = sorted({(k, m) for k, m, _ in by if (k, m) not in known})
    if extras:
        sys.exit("format_table4b.py: runs the registry does not list: %s" % ", ".join("%s %s" % e for e in extras))

    text = [title, ""]
    md = ["# Table 4b: the kernels beyond the paper, on Table 4's lattices", "", title.replace("\n", " "), ""]
    csv_rows = []
    for pad in pads:
        # Rank by mu_2 among the rows of this pad that have a run.
        l2 = sorted(by[(k["name"], m, pad)]["run"]["l2_mean"] for _, k, m in table if (k["name"], m, pad) in by)
        head = ["filter", "lattice", "coefficients"] + [n for _, n in METRICS] + ["rank (mu_2)"]
        body, group = [], None
        md_body = []
        for g, k, m in table:
            line = by.get((k["name"], m, pad))
            if g != group:
                group = g
                body.append([g] + [""] * (len(head) - 1))
                md_body.append(["**%s**" % g] + [""] * (len(head) - 1))
            if line is None:
                row = ["  " + k["description"], k["lattice"], m, "missing: no run"] + [""] * (len(METRICS))
                body.append(row)
                md_body.append([c.strip() for c in row])
                continue
            r = line["run"]
            row = ["  " + k["description"], k["lattice"], method_label(m, line["info"])]
            row += ["%.6f" % r[key] for key, _ in METRICS] + ["%d" % (l2.index(r["l2_mean"]) + 1)]
            body.append(row)
            md_body.append([c.strip() for c in row])
            eps = line["info"].get("bccvol:epsilon", "") if m == "fft" else ""
            gain = line["info"].get("bccvol:noise_gain", "")
            for key, name in METRICS:
                csv_rows.append([g, k["name"], k["lattice"], k["description"], m, eps, gain, pad, name, "%.9g" % r[key]])
        text += ["pad %d" % pad] + lib.text_table(head, body) + [""]
        md += ["## pad %d" % pad, ""] + lib.md_table(head, md_body) + [""]

    # Quasi-interpolation against the exact prefilter, and each kernel's best coefficients.
    summary = []
    for pad in pads:
        for _, k, m in table:
            if not m.startswith("quasi:"):
                continue
            q, f = by.get((k["name"], m, pad)), by.get((k["name"], "fft", pad))
            if q and f:
                summary.append("pad %d: %s %s: mu_2 %.6f against %.6f prefiltered (x %.2f), noise gain %s against %s"
                               % (pad, k["name"], m, q["run"]["l2_mean"], f["run"]["l2_mean"],
                                  q["run"]["l2_mean"] / f["run"]["l2_mean"], q["info"].get("bccvol:noise_gain", "?"),
                                  f["info"].get("bccvol:noise_gain", "?")))
        for g in (NEW, PAPER):
            best = min(((by[(k["name"], m, pad)]["run"]["l2_mean"], k["name"], m) for gg, k, m in table
                        if gg == g and (k["name"], m, pad) in by), default=None)
            if best:
                summary.append("pad %d: lowest mu_2 %s: %s (%s), %.6f" % (pad, g.lower(), best[1], best[2], best[0]))
    text += ["Quasi-interpolation against the exact prefilter, and the best of each group"] + ["  " + s for s in summary]
    md += ["## Quasi-interpolation against the exact prefilter", ""] + ["- " + s for s in summary] + [""]
    lib.print_text("\n".join(text))

    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.out, "table4b")
    lib.write_csv(base + ".csv", ["group", "kernel", "lattice", "filter", "method", "epsilon", "noise_gain", "pad",
                                  "metric", "ours"], csv_rows)
    lib.write_text(base + ".md", "\n".join(md))
    print("\nwrote %s.md, %s.csv, %s.jsonl" % (base, base, base))


if __name__ == "__main__":
    main()
