#!/usr/bin/env python3
"""Issue 19's cost target: bcc-quintic least squares at ratio 0.5 against resample's default
path plus the prefilter, run one after the other (the machine's load then weighs on both).

Prints each command's wall, user and system seconds and peak RSS (wait4's, the process and
the children it waited for), the least squares' wall and peak as multiples of the default
path's (sum of the two walls, the larger of the two peaks), and both RMSEs by `bccvol eval
OUT --kernel bcc-quintic --reference SCAN`. Targets: at most 4x the wall, 3x the peak.

usage: bench_least_squares_cost.py --build DIR --scan SCAN [--kernel K] [--ratio R]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time


def run(cmd):
    """(wall s, user s, sys s, peak kB) of cmd, which must succeed."""
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, ru = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("bench_least_squares_cost.py: failed: " + " ".join(cmd))
    return wall, ru.ru_utime, ru.ru_stime, ru.ru_maxrss


def rmse(bccvol, out, kernel, scan):
    text = subprocess.run([bccvol, "eval", out, "--kernel", kernel, "--reference", scan], check=True,
                          capture_output=True, text=True).stdout
    m = re.search(r"RMSE = ([0-9.eE+-]+)", text)
    return float(m.group(1)) if m else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--scan", required=True)
    ap.add_argument("--kernel", default="bcc-quintic")
    ap.add_argument("--ratio", default="0.5")
    a = ap.parse_args()
    bccvol = os.path.join(a.build, "bccvol")
    with tempfile.TemporaryDirectory() as tmp:
        ls, s, p = (os.path.join(tmp, n) for n in ("ls.vdb", "s.vdb", "p.vdb"))
        target = ["--lattice", "bcc", "--samples-ratio", a.ratio]
        rows = [
            ("least squares (default iterations)",
             run([bccvol, "resample", a.scan] + target + ["--filter", "least-squares", "--for", a.kernel, "-q", "-o", ls])),
            ("resample (default path)", run([bccvol, "resample", a.scan] + target + ["-q", "-o", s])),
            ("prefilter", run([bccvol, "prefilter", s, "--kernel", a.kernel, "-q", "-o", p])),
        ]
        info = subprocess.run([bccvol, "info", ls], check=True, capture_output=True, text=True).stdout
        it = re.search(r"after (\d+) iterations", info)
        print("least-squares cost, %s at ratio %s on %s:" % (a.kernel, a.ratio, os.path.basename(a.scan)))
        for name, (wall, user, sys_, peak) in rows:
            print("  %-36s %7.2f s wall %7.2f s user %6.2f s sys %8d kB peak" % (name, wall, user, sys_, peak))
        base_wall = rows[1][1][0] + rows[2][1][0]
        base_user = rows[1][1][1] + rows[2][1][1]
        base_peak = max(rows[1][1][3], rows[2][1][3])
        print("  ratio: %.2fx the wall (target <= 4), %.2fx the user time, %.2fx the peak (target <= 3); %s iterations"
              % (rows[0][1][0] / base_wall, rows[0][1][1] / base_user, rows[0][1][3] / base_peak,
                 it.group(1) if it else "?"))
        print("  RMSE: least squares %.4f, default path plus prefilter %.4f"
              % (rmse(bccvol, ls, a.kernel, a.scan), rmse(bccvol, p, a.kernel, a.scan)))


if __name__ == "__main__":
    main()
