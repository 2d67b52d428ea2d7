#!/usr/bin/env python3
"""The points of scripts/stability.sh's alternating example: four on the primary coset,
four on the secondary, four at doubled-grid cell centres, all interior (no kernel reaches
the clamped edge). Writes them to --points for `bccvol eval --at` and prints the JSON line
that names their classes. The volume's box and doubled-grid step come from bccvol info."""
import argparse
import json

import lib

# Doubled-grid coordinates: all even = primary coset, all odd = secondary; the centre of a
# doubled-grid cell lies midway between its one primary and one secondary corner.
GROUPS = [("primary", [(6, 6, 6), (8, 6, 8), (6, 8, 10), (8, 8, 8)]),
          ("secondary", [(7, 7, 7), (9, 7, 9), (7, 9, 9), (7, 7, 9)]),
          ("cell centre", [(6.5, 6.5, 6.5), (7.5, 7.5, 7.5), (8.5, 6.5, 7.5), (6.5, 8.5, 9.5)])]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--bccvol", required=True)
    ap.add_argument("--volume", required=True, help="the BCC volume of the pattern")
    ap.add_argument("--points", required=True, help="the file to write for eval --at")
    a = ap.parse_args()
    info = json.loads(lib.run([a.bccvol, "info", a.volume, "--json"]))
    if info["lattice"] != "bcc":
        raise SystemExit("alternating_points.py: expected a BCC volume, got %s %s" % (info["lattice"], a.volume))
    lo = [float(v) for v in info["box"].split()[:3]]
    step = [info["step_x"], info["step_y"], info["step_z"]]
    classes, pts = [], []
    with open(a.points, "w") as f:
        for name, uvw in GROUPS:
            for p in uvw:
                x = [l + c * h for l, c, h in zip(lo, p, step)]
                f.write("%.17g %.17g %.17g\n" % tuple(x))
                classes.append(name)
                pts.append(x)
    print(json.dumps({"section": "alternating-points", "size": info["size"], "classes": classes, "points": pts}))


if __name__ == "__main__":
    main()
