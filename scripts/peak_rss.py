#!/usr/bin/env python3
"""Run a command; print its wall time, peak resident memory and input/output sizes."""
import os
import resource
import subprocess
import sys
import time

t0 = time.time()
rc = subprocess.call(sys.argv[1:])
dt = time.time() - t0
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0  # KiB -> MiB
print("  %-70s %.1f s, peak RSS %.0f MiB, exit %d" % (" ".join(os.path.basename(a) if "/" in a else a for a in sys.argv[1:])[:70], dt, peak, rc))
sys.exit(rc)
