#!/usr/bin/env python3
"""The kernel registry for shell scripts: prints FIELD... of every kernel that passes each
--where, one kernel a line, in registry order (lattices in --lattice-order if given).

  kernels.py --bccvol BIN [--where KEY=VALUE | --where KEY!=VALUE]... [--lattice-order bcc,cc] FIELD...

A value compares as `bccvol kernels --json` writes it: strings bare, booleans true/false,
numbers as JSON numbers (so default_epsilon!=0 selects the kernels with an epsilon)."""
import argparse
import json
import re
import sys

import lib


def as_text(v):
    return v if isinstance(v, str) else json.dumps(v)


def matches(k, cond):
    m = re.fullmatch(r"(\w+)(!?=)(.*)", cond)
    if not m:
        sys.exit("kernels.py: expected --where KEY=VALUE or KEY!=VALUE, got '%s'" % cond)
    key, op, value = m.groups()
    if key not in k:
        sys.exit("kernels.py: the registry has no field '%s' (fields: %s)" % (key, ", ".join(k)))
    v = k[key]
    equal = (float(value) == v) if isinstance(v, (int, float)) and not isinstance(v, bool) else as_text(v) == value
    return equal == (op == "=")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bccvol", required=True)
    ap.add_argument("--where", action="append", default=[])
    ap.add_argument("--lattice-order", help="comma-separated: list these lattices' kernels in this order")
    ap.add_argument("fields", nargs="*", default=["name"])
    a = ap.parse_args()
    ks = [k for k in lib.kernels(a.bccvol) if all(matches(k, c) for c in a.where)]
    if a.lattice_order:
        order = a.lattice_order.split(",")
        ks = [k for lat in order for k in ks if k["lattice"] == lat]
    for k in ks:
        missing = [f for f in a.fields if f not in k]
        if missing:
            sys.exit("kernels.py: the registry has no field '%s'" % missing[0])
        print(" ".join(as_text(k[f]) for f in a.fields))


if __name__ == "__main__":
    main()
