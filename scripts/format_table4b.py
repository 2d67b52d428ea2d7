#!/usr/bin/env python3
"""Format Table 4b from scripts/table4b.sh's runs: Table 4's error measures for every
registry kernel and every kind of coefficients it has (the samples; the exact prefilter
where it does not interpolate; quasi-interpolation with each of its quasi_filters), the
kernels the paper lacks first, then the paper's from the same run.

The rows expected are the registry's (`bccvol kernels --json`); every number is read from
the runs file, and how the coefficients were made (method, epsilon, noise gain) from the
coefficient file's own metadata as the run recorded it. A row without a run says so.
The column "mu_2 floor (LS)" is the kernel's least-squares run (method "least-squares":
resample --function ml --filter least-squares --for K --dense N), the lowest mu_2 any
coefficients of K on that lattice reach up to the dense sampling's quadrature: the same
figure on every row of the kernel, so each row's distance from its floor reads across.
"""
import argparse
import os
import sys

import lib

METRICS = [("l1_mean", "mu_1"), ("l1_std", "sqrt(sigma_1)"), ("l2_mean", "mu_2"), ("l2_std", "sqrt(sigma_2)")]
NEW, PAPER = "Not in the paper", "In the paper (same run)"
LS = "least-squares"
FLOOR = "mu_2 floor (LS)"
CONVERGED = 1e-5  # normal residual / |A^T b|; table4b.sh fits to 1e-6 (resample's default stop is 1e-4)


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
    elif method == LS:
        ok = info["coefficients"] == run["kernel"] and info.get("bccvol:prefilter_method") == LS
    else:
        ok = info["coefficients"] == run["kernel"] and info.get("bccvol:prefilter_method") == method
    if not ok:
        sys.exit("format_table4b.py: the %s run of %s (pad %s) has coefficients '%s' made by '%s'"
                 % (method, run["kernel"], run["pad"], info["coefficients"], info.get("bccvol:prefilter_method", "-")))


def converged(line):
    """Whether the least-squares fit of this run reached the solver's tolerance (near enough)."""
    return float(line["info"].get("bccvol:least_squares_residual", "1")) <= CONVERGED


def floor_note(floor):
    """The least-squares column's header explained, with how its runs were made."""
    if not floor:
        return ""
    some = next(iter(floor.values()))["info"]
    dense = some.get("bccvol:source", "").split(" fitted")[0]
    return ("\n%s: the kernel's least-squares coefficients on the same lattice (resample --filter least-squares "
            "--for K; here %s), the approximation floor: the lowest mu_2 any coefficients of the kernel reach, "
            "up to the dense grid's quadrature and the solver's residual; one figure per kernel, on each of its rows; "
            "'x floor' is the row's mu_2 over it; *: the fit stopped at its iteration cap with a normal residual "
            "above %g, not yet the floor (it can lie above other coefficients)." % (FLOOR, dense, CONVERGED))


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
    by, floor = {}, {}
    for line in lines_in:
        r = line["run"]
        check_run(line, line["method"])
        if line["method"] == LS:  # keyed by the pad asked for: the fit chooses the file's own
            floor[(r["kernel"], int(line["asked_pad"] if line.get("asked_pad") is not None else r["pad"]))] = line
        else:
            by[(r["kernel"], line["method"], int(r["pad"]))] = line
    pads = sorted({p for _, _, p in by})
    first = lines_in[0]["run"]
    sizes = {}
    for line in lines_in:
        sizes[line["run"]["lattice"]] = line["run"]["size"]
    title = ("Table 4b - Marschner-Lobb, CC %s and BCC %s, N = %d random points (seed %d): every kernel with "
             "every kind of coefficients the registry gives it.\nsamples: reconstructed as sampled; prefiltered: "
             "bccvol prefilter's exact generalized interpolation (the registry's default epsilon where the kernel's "
             "spectrum has a zero); quasi-interpolated: prefilter --method quasi with the named filter.%s"
             % (sizes.get("cc", "?"), sizes.get("bcc", "?"), first["samples"], first["seed"], floor_note(floor)))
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
        if floor:
            head += [FLOOR, "x floor"]
        body, group = [], None
        md_body = []
        for g, k, m in table:
            line = by.get((k["name"], m, pad))
            if g != group:
                group = g
                body.append([g] + [""] * (len(head) - 1))
                md_body.append(["**%s**" % g] + [""] * (len(head) - 1))
            if line is None:
                row = ["  " + k["description"], k["lattice"], m, "missing: no run"] + [""] * (len(head) - 4)
                body.append(row)
                md_body.append([c.strip() for c in row])
                continue
            r = line["run"]
            row = ["  " + k["description"], k["lattice"], method_label(m, line["info"])]
            row += ["%.6f" % r[key] for key, _ in METRICS] + ["%d" % (l2.index(r["l2_mean"]) + 1)]
            if floor:
                f = floor.get((k["name"], pad))
                row += ["%.6f%s" % (f["run"]["l2_mean"], "" if converged(f) else "*"),
                        "%.3f" % (r["l2_mean"] / f["run"]["l2_mean"])] if f else ["no run", ""]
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
    group_of = {k["name"]: g for g, k, _ in table}
    desc_of = {k["name"]: k["description"] for _, k, _ in table}
    for (name, pad), f in sorted(floor.items(), key=lambda x: (x[0][1], x[0][0])):
        rows = [(by[(name, m, pad)]["run"]["l2_mean"], m) for _, k, m in table if k["name"] == name and (name, m, pad) in by]
        res = f["info"].get("bccvol:least_squares_residual", "?")
        if rows:
            b = min(rows)
            summary.append("pad %d: %s least squares: mu_2 %.6f, its best other coefficients (%s) %.6f (x %.3f); "
                           "normal residual %s after %s iterations" % (
                               pad, name, f["run"]["l2_mean"], b[1], b[0], b[0] / f["run"]["l2_mean"], res,
                               f["info"].get("bccvol:least_squares_iterations", "?")))
        for key, name_ in METRICS:
            csv_rows.append([group_of[name], name, f["run"]["lattice"], desc_of[name], LS, "", "", pad, name_,
                             "%.9g" % f["run"][key]])
    text += ["Quasi-interpolation against the exact prefilter, least squares against the best other coefficients, "
             "and the best of each group"] + ["  " + s for s in summary]
    md += ["## Quasi-interpolation against the exact prefilter, least squares against the best", ""] + ["- " + s for s in summary] + [""]
    lib.print_text("\n".join(text))

    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.out, "table4b")
    lib.write_csv(base + ".csv", ["group", "kernel", "lattice", "filter", "method", "epsilon", "noise_gain", "pad",
                                  "metric", "ours"], csv_rows)
    lib.write_text(base + ".md", "\n".join(md))
    print("\nwrote %s.md, %s.csv, %s.jsonl" % (base, base, base))


if __name__ == "__main__":
    main()
