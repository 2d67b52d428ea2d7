#!/usr/bin/env python3
"""The BCC/CC sample ratio at equal error from measured points, as a Markdown table.
stdin: lines 'KERNEL SAMPLES ERROR'; the --against kernel's lines are the CC points, every
other kernel's lines a BCC curve. For each CC point and BCC kernel: the BCC sample count
with the CC error, log-log between the two BCC points that bracket it
(sweep_accuracy.equal_error_ratio), over the CC count; 'outside' where none brackets it.
usage: equal_error.py --against CC_KERNEL < points"""
import argparse
import sys

import lib
from sweep_accuracy import equal_error_ratio


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--against", required=True, help="the CC kernel")
    a = ap.parse_args()
    curves = {}
    for n, line in enumerate(sys.stdin, 1):
        f = line.split()
        if not f:
            continue
        try:
            curves.setdefault(f[0], []).append((float(f[1]), float(f[2])))
        except (IndexError, ValueError):
            sys.exit("equal_error.py: line %d: expected 'KERNEL SAMPLES ERROR', given '%s'" % (n, line.strip()))
    if a.against not in curves:
        sys.exit("equal_error.py: expected points of the CC kernel %s, given kernels %s" % (a.against, ", ".join(curves)))
    cc = sorted(curves.pop(a.against))
    rows = []
    for kernel, pts in curves.items():
        bcc = sorted(pts)
        found = dict(equal_error_ratio(cc, bcc))
        for n_cc, e_cc in cc:
            q = found.get(n_cc)
            rows.append([kernel, a.against, "%d" % n_cc, "%.4g" % e_cc,
                         "%d" % round(q * n_cc) if q is not None else "outside %.4g..%.4g" % (
                             min(e for _, e in bcc), max(e for _, e in bcc)),
                         "%.3f" % q if q is not None else "-"])
    print("\n".join(lib.md_table(["BCC kernel", "CC kernel", "CC samples", "CC error", "BCC samples at that error",
                                  "BCC/CC"], rows)))


if __name__ == "__main__":
    main()
