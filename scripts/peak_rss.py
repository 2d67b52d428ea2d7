#!/usr/bin/env python3
"""Run a command; print its wall time, peak resident memory and input/output sizes.

peak RSS is the kernel's: the largest of the command and its descendants (getrusage of the
children), never their sum. With --tree first, the command and every descendant are also
polled (every 2 ms) for their own VmHWM, and the sum of those peaks is printed too: the
memory to count when a command runs part of its work in a child process (bccvol reads VDB
files in one, docs/DESIGN.md §files). Polling can miss growth in a process's last 2 ms, so the
sum is at least the kernel's figure (it is raised to it) and close to the true total. That
sum is an upper bound on what the tree holds at one time (a child that exits before its
parent grows never holds its peak beside the parent's); the largest sum of the processes'
current RSS over the polls (VmRSS) is printed beside it as the tree's peak at one time
(a lower bound: a spike between two polls is missed).
--of BYTES (after --tree) also prints both figures as multiples of BYTES (an input's size).

usage: peak_rss.py [--tree [--of BYTES]] COMMAND...
"""
import os
import resource
import subprocess
import sys
import time


def vm_kib(pid):
    """(VmHWM, VmRSS) of pid in KiB, zeros once it has gone."""
    hwm = rss = 0
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    hwm = int(line.split()[1])
                elif line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
    except (OSError, ValueError):
        pass
    return hwm, rss


def children(pid):
    out = []
    try:
        for tid in os.listdir("/proc/%d/task" % pid):
            with open("/proc/%d/task/%s/children" % (pid, tid)) as f:
                out += [int(c) for c in f.read().split()]
    except OSError:
        pass
    return out


cmd = sys.argv[1:]
tree = bool(cmd) and cmd[0] == "--tree"
of = 0
if tree:
    cmd = cmd[1:]
    if cmd and cmd[0] == "--of":
        of = float(cmd[1])
        cmd = cmd[2:]
t0 = time.time()
proc = subprocess.Popen(cmd)
peaks = {}
at_once = 0  # KiB: the largest sum of current RSS over one poll
if tree:
    while proc.poll() is None:
        todo = [proc.pid]
        now = 0
        while todo:
            p = todo.pop()
            hwm, rss = vm_kib(p)
            peaks[p] = max(peaks.get(p, 0), hwm)
            now += rss
            todo += children(p)
        at_once = max(at_once, now)
        time.sleep(0.002)
rc = proc.wait()
dt = time.time() - t0
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0  # KiB -> MiB
name = " ".join(os.path.basename(a) if "/" in a else a for a in cmd)[:70]
print("  %-70s %.1f s, peak RSS %.0f MiB, exit %d" % (name, dt, peak, rc))
if tree:
    total = max(sum(peaks.values()) / 1024.0, peak)
    ratio = ""
    if of > 0:
        mib = of / 1048576.0
        ratio = ": %.2fx (max), %.2fx (sum of peaks) and %.2fx (at one time) the %.0f MiB input" % (
            peak / mib, total / mib, at_once / 1024.0 / mib, mib)
    print("  %-70s processes %d, sum of their peaks %.0f MiB (%s MiB), at one time %.0f MiB%s" % (
        "", len(peaks), total, " + ".join("%.0f" % (peaks[p] / 1024.0) for p in sorted(peaks)), at_once / 1024.0,
        ratio))
sys.exit(rc)
