#!/usr/bin/env python3
"""Format results/table1.{md,csv} from scripts/table1.sh's runs (render --count-fetches
--json, one per kernel variant): the registry's count, the shader's and the paper's.
Exits 1 when the shader's count differs from the registry's anywhere."""
import argparse
import os
import sys

import lib


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--paper", required=True)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    paper = {(r["kernel"], r["fetch"]): r for r in lib.read_paper(a.paper)}
    runs = lib.read_jsonl(a.runs)
    renderer = runs[0]["gl_renderer"]
    head = ["kernel", "form", "fetch", "registry", "shader (measured)", "paper", "paper as printed"]
    rows, bad = [], []
    for r in runs:
        lo, hi = r["fetches_measured_min"], r["fetches_measured_max"]
        measured = "%g" % lo if lo == hi else "%g..%g" % (lo, hi)
        if not (lo == hi == r["fetches_per_sample"]):
            bad.append(r["variant"])
        p = paper.get((r["kernel"], r["fetch"]))
        rows.append([r["kernel"], r["form"], r["fetch"], str(r["fetches_per_sample"]), measured,
                     p["paper"] if p else "-", p["printed"] if p else "(not in the paper)"])
    # The paper's n.a. cells: variants that do not exist, so no run.
    for (k, f), p in paper.items():
        if not any(r["kernel"] == k and r["fetch"] == f for r in runs):
            rows.append([k, "-", f, "n.a.", "n.a.", p["paper"], p["printed"]])
    title = ("Table 1 - texture fetches per reconstruction: registry | counted in the shader "
             "(bccvol render --count-fetches, every ray of a %dx%d image) | paper.\nGL renderer: %s"
             % (runs[0]["width"], runs[0]["height"], renderer))
    verdict = ("shader counts differ from the registry: " + ", ".join(bad)) if bad else \
              "every shader count equals the registry's (%d variants)" % len(runs)
    print("\n".join([title, ""] + lib.text_table(head, rows) + ["", verdict]))
    md = [lib.md_title(title), ""] + lib.md_table(head, rows) + ["", verdict]
    lib.write_text(os.path.join(a.out, "table1.md"), "\n".join(md) + "\n")
    lib.write_csv(os.path.join(a.out, "table1.csv"), head + ["gl_renderer"], [r + [renderer] for r in rows])
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
