#!/usr/bin/env python3
"""Tables 2 and 3 (frames per second, scripts/table3.sh): which rows to run, and the
formatting of results/table{2,3}.{md,csv} from the runs.

The rows are the paper CSV's, then one per variant of LAYOUT that a registry kernel has and
the paper lacks (a kernel the paper has not, or a LIN variant it had not), labelled from
the registry, with an empty paper column. Their ratio divides as the paper's rows do: by
the same kernel's row (Table 2, pp-form over B-form) or by the table's reference row
(Table 3, trilinear CC B-spline with LIN fetches).

  format_table3.py --paper CSV --bccvol BIN --list-rows     # 'row kernel form fetch lattice' a line
  format_table3.py --paper CSV --bccvol BIN --runs JSONL --out DIR --name tableN
"""
import argparse
import os

import lib

# Which kernels (by registry family) and variants (form, fetch) each table has; a LIN
# variant only for a kernel with LIN fetches.
LAYOUT = {
    "table2": (lambda family: family == "box-spline", [("b", "nn"), ("pp", "nn")]),
    "table3": (lambda family: family != "nearest", [("pp", "nn"), ("pp", "lin")]),
}


def table_rows(name, paper, registry):
    """The paper's rows (dicts with row, kernel, form, fetch, ratio_to, label and the paper
    columns), then those of the variants it lacks."""
    rows = [dict(p) for p in paper]
    has_family, variants = LAYOUT[name]
    columns = [c for c in paper[0] if c not in ("row", "kernel", "form", "fetch", "ratio_to", "label")]
    by_row = {p["row"]: p for p in paper}
    refs = [(p, by_row[p["ratio_to"]]) for p in paper if p["ratio_to"]]
    # Table 2: each ratio divides by a row of the same kernel (its denominator variant);
    # Table 3: every ratio by one reference row.
    own = bool(refs) and all(q["kernel"] == p["kernel"] for p, q in refs)
    numerators = {(p["form"], p["fetch"]) for p, _ in refs}
    denominator = {(q["form"], q["fetch"]) for _, q in refs}
    reference = {p["ratio_to"] for p in paper if p["ratio_to"]}
    have = {(p["kernel"], p["form"], p["fetch"]): p["row"] for p in paper}
    next_row = max(int(p["row"]) for p in paper) + 1
    new = []
    for k in registry:
        if not has_family(k["family"]):
            continue
        for form, fetch in variants:
            if (fetch == "lin" and k["fetch_lin"] == 0) or (k["name"], form, fetch) in have:
                continue
            have[(k["name"], form, fetch)] = str(next_row)
            new.append(dict({c: "" for c in columns}, row=str(next_row), kernel=k["name"], form=form, fetch=fetch,
                            label="%s (%s-form) (%s)" % (k["description"], "B" if form == "b" else form, fetch.upper())))
            next_row += 1
    for r in new:
        if own:
            to = [have.get((r["kernel"],) + d, "") for d in denominator] if (r["form"], r["fetch"]) in numerators else []
            r["ratio_to"] = to[0] if len(to) == 1 else ""
        else:
            r["ratio_to"] = min(reference) if len(reference) == 1 else ""
    return rows + new


def paper_cell(v):
    return v if v != "" else "-"


def write_tables(rows, runs, out, name):
    first = runs[0]["run"]
    datasets = list(dict.fromkeys((r["dataset"], r["column"]) for r in runs))
    fps = {(r["dataset"], r["row"]): r["run"]["fps"] for r in runs}
    by_row = {p["row"]: p for p in rows}
    skip = any(r["run"].get("skip", False) for r in runs)
    title = ("%s - frames per second at %dx%d, step %g voxels, median of %d frames (bccvol render --bench%s); "
             "ours | paper (NVIDIA GeForce 8800 GTX).\nGL renderer: %s"
             % ("Table " + name[5:], first["width"], first["height"], first["step"], first["frames"],
                " with empty-space skipping, not comparable with the paper" if skip else " --no-skip",
                first["gl_renderer"]))
    head = ["row", "method"]
    for ds, col in datasets:
        head += ["%s fps (paper %s)" % (ds, col), "%s ratio" % ds]
    ratio_name = {p["ratio_to"] for p in rows if p["ratio_to"]}
    body, csv_rows = [], []
    for p in rows:
        cells = [p["row"], p["label"]]
        for ds, col in datasets:
            ours = fps[(ds, p["row"])]
            cells.append("%.3g | %s" % (ours, paper_cell(p[col])))
            ratio = ours_ratio = paper_ratio = ""
            if p["ratio_to"]:
                ours_ratio = ours / fps[(ds, p["ratio_to"])]
                ref = by_row[p["ratio_to"]][col]
                if p[col] and ref:
                    paper_ratio = float(p[col]) / float(ref)
                ratio = "%.2f | %s" % (ours_ratio, "%.2f" % paper_ratio if paper_ratio != "" else "-")
            cells.append(ratio)
            csv_rows.append([p["row"], p["label"], p["kernel"], p["form"], p["fetch"], ds, "%.6g" % ours, p[col],
                             "%.6g" % ours_ratio if ratio else "", "%.6g" % paper_ratio if paper_ratio != "" else "",
                             p["ratio_to"], first["gl_renderer"], "%dx%d" % (first["width"], first["height"]),
                             first["frames"]])
        body.append(cells)
    pairs = ["row %s / row %s" % (p["row"], p["ratio_to"]) for p in rows if p["ratio_to"] and p["row"] != p["ratio_to"]]
    note = "ratio (ours | paper): fps of " + ("; ".join(pairs) if len(ratio_name) > 1 else "every row / row %s" % min(ratio_name))
    print("\n".join([title, ""] + lib.text_table(head, body) + ["", note]))
    md = [lib.md_title(title), ""] + lib.md_table(head, [[c.replace("|", "/") for c in b] for b in body])
    md += ["", note.replace("|", "/")]
    lib.write_text(os.path.join(out, name + ".md"), "\n".join(md) + "\n")
    lib.write_csv(os.path.join(out, name + ".csv"),
                  ["row", "label", "kernel", "form", "fetch", "dataset", "ours_fps", "paper_fps", "ours_ratio",
                   "paper_ratio", "ratio_to", "gl_renderer", "size", "frames"], csv_rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--paper", required=True)
    ap.add_argument("--bccvol", required=True)
    ap.add_argument("--list-rows", action="store_true")
    ap.add_argument("--runs")
    ap.add_argument("--out")
    ap.add_argument("--name", help="tableN, the paper CSV's name (the default)")
    a = ap.parse_args()
    registry = lib.kernels(a.bccvol)
    name = os.path.splitext(os.path.basename(a.paper))[0]
    if name not in LAYOUT:
        ap.error("expected the paper CSV of %s, got %s" % (" or ".join(LAYOUT), a.paper))
    if a.name and a.name != name:
        ap.error("--name %s does not match the paper CSV %s" % (a.name, a.paper))
    rows = table_rows(name, lib.read_paper(a.paper), registry)
    if a.list_rows:
        lattice = {k["name"]: k["lattice"] for k in registry}
        for p in rows:
            print(p["row"], p["kernel"], p["form"], p["fetch"], lattice[p["kernel"]])
        return
    if not (a.runs and a.out):
        ap.error("expected --runs and --out (or --list-rows)")
    write_tables(rows, lib.read_jsonl(a.runs), a.out, name)


if __name__ == "__main__":
    main()
