#!/usr/bin/python3
"""The kernel table of docs/DESIGN.md §kernels is the registry's, not a copy that drifts: one row
per `bccvol kernels --json` line, in registry order, and every cell equal to what the
registry says (issue 18 found 8 of 12 rows and 4 of 6 family spellings). The table is the
one whose header row starts `| name | family |`; a second such table would be ambiguous and
is refused.

usage: tests/test_kernel_table.py BCCVOL SOURCE_DIR
"""
import json
import os
import subprocess
import sys

DOC = os.path.join("docs", "DESIGN.md")


def fail(msg):
    print("test_kernel_table: " + msg, file=sys.stderr)
    sys.exit(1)


def number(x):
    return "%g" % x


# Each column: its header, and the cell the registry row implies. The spellings are the
# JSON's (family, alternating) so that nothing is translated by hand.
COLUMNS = [
    ("name", lambda k: "`%s`" % k["name"]),
    ("family", lambda k: k["family"]),
    ("support", lambda k: number(k["support"])),
    ("deg", lambda k: str(k["degree"])),
    ("C^k", lambda k: "–" if k["continuity"] < 0 else "C%d" % k["continuity"]),
    ("interp.", lambda k: "yes" if k["interpolating"] else "no"),
    ("points", lambda k: str(k["points"])),
    ("NN", lambda k: str(k["fetch_nn"])),
    ("LIN", lambda k: "n.a." if k["fetch_lin"] == 0 else str(k["fetch_lin"])),
    ("default ε", lambda k: number(k["default_epsilon"])),
    ("mirror", lambda k: "yes" if k["mirror_boundary"] else "no"),
    ("quasi", lambda k: k["quasi_filters"] or "–"),
    ("CC counterpart", lambda k: "`%s`" % k["cc_counterpart"] if k["cc_counterpart"] else "–"),
    ("alternating", lambda k: "–" if k["alternating"] == "n/a" else k["alternating"]),
]


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def doc_table(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    starts = [i for i, l in enumerate(lines) if l.startswith("| name | family |")]
    if len(starts) != 1:
        fail("expected one kernel table (a header row starting '| name | family |') in %s, found %d"
             % (path, len(starts)))
    i = starts[0]
    header = cells(lines[i])
    rows = []
    for j in range(i + 2, len(lines)):  # past the header and its |---| line
        if not lines[j].startswith("|"):
            break
        rows.append((j + 1, cells(lines[j])))
    return i + 1, header, rows


def main():
    if len(sys.argv) != 3:
        fail("usage: test_kernel_table.py BCCVOL SOURCE_DIR")
    bccvol, src = sys.argv[1], sys.argv[2]
    out = subprocess.run([bccvol, "kernels", "--json"], check=True, capture_output=True, text=True).stdout
    registry = [json.loads(l) for l in out.splitlines() if l.strip()]
    if not registry:
        fail("'%s kernels --json' printed no kernel" % bccvol)
    path = os.path.join(src, DOC)
    at, header, rows = doc_table(path)
    want_header = [c for c, _ in COLUMNS]
    if header != want_header:
        fail("%s:%d: expected the columns %s, found %s" % (DOC, at, want_header, header))
    bad = []
    names = [r[1][0] for r in rows]
    want_names = ["`%s`" % k["name"] for k in registry]
    if names != want_names:
        bad.append("%s:%d: expected the rows %s (registry order), found %s"
                   % (DOC, at, " ".join(want_names), " ".join(names)))
    by_name = {r[1][0]: r for r in rows}
    for k in registry:
        row = by_name.get("`%s`" % k["name"])
        if row is None:
            continue
        line, got = row
        if len(got) != len(COLUMNS):
            bad.append("%s:%d: %s: expected %d cells, found %d" % (DOC, line, k["name"], len(COLUMNS), len(got)))
            continue
        for (col, cell), value in zip(COLUMNS, got):
            if cell(k) != value:
                bad.append("%s:%d: %s, column '%s': the registry says '%s', the table '%s'"
                           % (DOC, line, k["name"], col, cell(k), value))
    if bad:
        fail("the kernel table disagrees with 'bccvol kernels --json':\n  " + "\n  ".join(bad))
    print("test_kernel_table: %d kernels, %d columns each, as the registry has them" % (len(registry), len(COLUMNS)))


if __name__ == "__main__":
    main()
