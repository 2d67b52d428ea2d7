#!/usr/bin/env python3
"""faces_measure.py SCAN.nhdr|nrrd MARGIN NAME=BACK.nrrd...: per face and whole-volume RMSE of each
round trip BACK against SCAN over every scan sample (numpy; NRRD raw or gzip, the data inline or
in a detached file), interior = farther than MARGIN samples from each face. The first NAME is the
default boundary: exit 1 when its whole RMSE exceeds 1.15x the interior's, or a value lies outside
the scan's range by more than the interior's largest error (issue 20)."""
import os
import sys
import zlib

import numpy as np

TYPES = {"float": "<f4", "short": "<i2", "int16": "<i2", "uchar": "u1", "ushort": "<u2"}


def read_nrrd(path):
    raw = open(path, "rb").read()
    head, data = raw.split(b"\n\n", 1) if b"\n\n" in raw else (raw, b"")
    fields = dict(l.split(": ", 1) for l in head.decode().splitlines()[1:] if ": " in l and not l.startswith("#"))
    if "data file" in fields:
        data = open(os.path.join(os.path.dirname(path), fields["data file"]), "rb").read()
    if fields.get("encoding") in ("gzip", "gz"):
        data = zlib.decompress(data, 31)
    sizes = [int(x) for x in fields["sizes"].split()]
    return np.frombuffer(data, dtype=TYPES[fields["type"]]).reshape(sizes[::-1]).astype(np.float64)


def main():
    scan, margin, runs = read_nrrd(sys.argv[1]), int(sys.argv[2]), [a.split("=", 1) for a in sys.argv[3:]]
    m = margin
    print(f"scan {sys.argv[1]}: {'x'.join(map(str, scan.shape[::-1]))}, values {scan.min():.1f} .. {scan.max():.1f}; "
          f"interior: farther than {m} samples from each face")
    print(f"| boundary | RMSE whole | interior | ratio | max interior error | output range | x- | x+ | y- | y+ | z- | z+ | z=0 slice rms / max |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ok = True
    for i, (name, path) in enumerate(runs):
        back = read_nrrd(path)
        e = back - scan
        inner = e[m:-m, m:-m, m:-m]
        whole, interior, worst = np.sqrt(np.mean(e ** 2)), np.sqrt(np.mean(inner ** 2)), np.abs(inner).max()
        faces = [e[:, :, :m], e[:, :, -m:], e[:, :m], e[:, -m:], e[:m], e[-m:]]
        print(f"| {name} | {whole:.3f} | {interior:.3f} | {whole / interior:.3f} | {worst:.1f} | "
              f"{back.min():.1f} .. {back.max():.1f} | " + " | ".join(f"{np.sqrt(np.mean(f ** 2)):.2f}" for f in faces) +
              f" | {np.sqrt(np.mean(e[0] ** 2)):.1f} / {np.abs(e[0]).max():.0f} |")
        if i == 0:
            ok = whole <= 1.15 * interior and back.min() >= scan.min() - worst and back.max() <= scan.max() + worst
    if not ok:
        print(f"faces_measure.py: {runs[0][0]} misses the criterion (1.15x, range)", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
