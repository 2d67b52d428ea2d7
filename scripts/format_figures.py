#!/usr/bin/env python3
"""Format results/figures/figures.{md,csv} from scripts/figures.sh's runs (one render --json
per panel of Figures 7 and 8): the angle statistics over the hit pixels, and the images."""
import argparse
import os

import lib


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    runs = lib.read_jsonl(a.runs)
    r0 = runs[0]["run"]
    title = ("Figures 7 and 8 - Marschner-Lobb, iso 0.5, %dx%d: angle between the reconstructed and the analytic "
             "normal over the hit pixels, degrees.\nGL renderer: %s" % (r0["width"], r0["height"], r0["gl_renderer"]))
    head = ["panel", "reconstruction", "coefficients", "hit pixels", "mean", "median", "95th percentile", "image",
            "error image"]
    rows = [[r["panel"], r["label"], r["run"]["coefficients"], str(r["run"]["angle_hits"]), "%.2f" % r["run"]["angle_mean"],
             "%.2f" % r["run"]["angle_median"], "%.2f" % r["run"]["angle_p95"], "fig%s.png" % r["panel"],
             "fig%s-error.png" % r["panel"]] for r in runs]
    print("\n".join([title, ""] + lib.text_table(head, rows)))
    md = [lib.md_title(title), ""] + lib.md_table(head, [r[:7] + ["![](%s)" % r[7], "![](%s)" % r[8]] for r in rows])
    lib.write_text(os.path.join(a.out, "figures.md"), "\n".join(md) + "\n")
    lib.write_csv(os.path.join(a.out, "figures.csv"), head + ["gl_renderer"], [r + [r0["gl_renderer"]] for r in rows])


if __name__ == "__main__":
    main()
