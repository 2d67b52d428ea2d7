#!/usr/bin/env bash
# Table 1 of the paper: texture fetches per reconstruction, for every kernel and variant
# (pp and B-form with NN fetches, pp-form with LIN fetches where the kernel has them):
# the registry's number (bccvol kernels), the number the shader itself counts along every
# ray (bccvol render --count-fetches) and the paper's (scripts/paper/table1.csv), written to
# results/table1.{md,csv} and the terminal. Exits 1 when the shader's count differs from the
# registry's anywhere, 77 when no GL context can be made (ctest reports it skipped).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
size=32
gl=auto
quiet=0
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--quick] [--gl auto|egl|osmesa] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) size=12; shift ;;
    --gl) gl=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "table1.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
require_gl "$gl"
mkdir -p "$out/volumes"

# The count per reconstruction does not depend on the data or its size: small volumes.
cc="$out/volumes/ml-cc16.vdb"
bcc="$out/volumes/ml-bcc12.vdb"
"$bccvol" resample --function ml --lattice cc --size 16 --pad 2 -q -o "$cc"
"$bccvol" resample --function ml --lattice bcc --size 12x12x24 --pad 2 -q -o "$bcc"

runs="$out/table1.jsonl.tmp"
: > "$runs"
"$bccvol" kernels --json | python3 -c '
import json, sys
for l in sys.stdin:
    k = json.loads(l)
    print(k["name"], k["lattice"], k["fetch_lin"])' |
while read -r k lattice lin; do
  vol=$cc; [ "$lattice" = bcc ] && vol=$bcc
  variants="pp:nn b:nn"; [ "$lin" -gt 0 ] && variants="$variants pp:lin"
  for v in $variants; do
    step "$k ${v%:*}-form ${v#*:}"
    # --force: the count is the same whatever coefficients the file holds.
    "$bccvol" render "$vol" --kernel "$k" --form "${v%:*}" --fetch "${v#*:}" --gl "$gl" --size "${size}x$size" \
      --iso 0.5 --count-fetches --force --json >> "$runs"
  done
done
mv "$runs" "$out/table1.jsonl"

python3 - "$here/paper/table1.csv" "$out" <<'PY'
import csv, json, sys
paper_path, out = sys.argv[1], sys.argv[2]
paper = {(r["kernel"], r["fetch"]): r for r in csv.DictReader(l for l in open(paper_path) if not l.startswith("#"))}
runs = [json.loads(l) for l in open(out + "/table1.jsonl")]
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
widths = [max(len(x) for x in col) for col in zip(head, *rows)]
fmt = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths))
text = [title, "", fmt(head), "-" * len(fmt(head))] + [fmt(r) for r in rows]
verdict = ("shader counts differ from the registry: " + ", ".join(bad)) if bad else \
          "every shader count equals the registry's (%d variants)" % len(runs)
text += ["", verdict]
print("\n".join(text))
md = ["# " + title.replace("\n", "\n\n"), "", "| " + " | ".join(head) + " |",
      "|" + "|".join("---" for _ in head) + "|"] + ["| " + " | ".join(r) + " |" for r in rows] + ["", verdict]
open(out + "/table1.md", "w").write("\n".join(md) + "\n")
with open(out + "/table1.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(head + ["gl_renderer"])
    for r in rows:
        w.writerow(r + [renderer])
sys.exit(1 if bad else 0)
PY
