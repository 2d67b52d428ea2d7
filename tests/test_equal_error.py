#!/usr/bin/env python3
"""scripts/equal_error.py (Figure 10's BCC/CC sample ratio at equal error): on power-law
curves the log-log interpolation is exact, so the ratio is known in closed form; a CC error
outside the BCC range gives no ratio; malformed input is one line on stderr and exit 1.
usage: test_equal_error.py (no arguments; runs the script beside it)"""
import os
import subprocess
import sys

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "equal_error.py")


def run(text, *args):
    return subprocess.run([sys.executable, script] + list(args), input=text, capture_output=True, text=True)


# BCC error 3 n^-0.5 at 1e4, 4e4, 9e4 samples; CC 0.02 at 5e4: the BCC count with error
# 0.02 is (3 / 0.02)^2 = 22500, a ratio 0.45 (between the first two BCC points).
points = "bcc-k 10000 0.03\nbcc-k 40000 0.015\nbcc-k 90000 0.01\ncc-k 50000 0.02\ncc-k 1000 1.0\n"
r = run(points, "--against", "cc-k")
assert r.returncode == 0, r.stderr
rows = [l for l in r.stdout.splitlines() if l.startswith("| bcc-k")]
assert len(rows) == 2, r.stdout
cells = {l.split("|")[3].strip(): [c.strip() for c in l.strip("|").split("|")] for l in rows}
assert cells["50000"][4] == "22500" and cells["50000"][5] == "0.450", cells
# The CC error 1.0 lies above every BCC error: no ratio, the range named.
assert cells["1000"][5] == "-" and cells["1000"][4].startswith("outside 0.01..0.03"), cells

for bad, message in (("bcc-k 100\n", "line 1"), ("bcc-k 10 0.1\n", "expected points of the CC kernel cc-k")):
    r = run(bad, "--against", "cc-k")
    assert r.returncode == 1 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, (bad, r.stderr)
print("test_equal_error: exact on power laws, none outside the range, one-line errors")
