"""What the paper scripts share: running bccvol, the kernel registry, JSON lines, the
paper's CSVs, and the text / Markdown / CSV table layouts every table is written in."""
import csv
import json
import math
import os
import subprocess
import sys
import time


def run(cmd, timeout=None):
    """stdout of cmd; exits with cmd's stderr when it fails."""
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    if r.returncode != 0:
        raise SystemExit("%s failed (exit %d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r.stdout


def timed_run(cmd):
    """(wall seconds, stdout) of cmd."""
    t0 = time.time()
    out = run(cmd)
    return time.time() - t0, out


def bccvol(build, script):
    """The bccvol binary under build; exits naming script when there is none."""
    b = os.path.join(build, "bccvol")
    if not os.access(b, os.X_OK):
        sys.exit("%s: expected the bccvol binary at %s (run make first)" % (script, b))
    return b


def kernels(bccvol_path):
    """The registry (`bccvol kernels --json`), one dict per kernel, in registry order."""
    return [json.loads(l) for l in run([bccvol_path, "kernels", "--json"]).splitlines() if l.strip()]


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(l) for l in f if l.strip()]


def write_jsonl(path, rows):
    write_text(path, "".join(json.dumps(r) + "\n" for r in rows))


def read_paper(path):
    """A scripts/paper/*.csv: its rows as dicts, the '#' comment lines skipped."""
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def write_text(path, text):
    """Written under a temporary name and renamed: no partial file."""
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_csv(path, head, rows):
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)
    os.replace(path + ".tmp", path)


def text_table(head, rows):
    """Columns padded to their widest cell, the head underlined."""
    widths = [max(len(x) for x in col) for col in zip(head, *rows)]

    def fmt(cells):
        return "  ".join(c.ljust(w) for c, w in zip(cells, widths))
    return [fmt(head), "-" * len(fmt(head))] + [fmt(r) for r in rows]


def md_table(head, rows):
    return (["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows])


def md_title(title):
    """A table title as a Markdown heading; its further lines become paragraphs."""
    return "# " + title.replace("\n", "\n\n")


def print_text(text):
    """Print, surviving a closed pipe (e.g. into head): the files still get written."""
    try:
        print(text)
    except BrokenPipeError:
        sys.stdout = None


def fit_loglog(points):
    """Slope and intercept of log(t) = a log(n) + b over points (n, t)."""
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    a = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else float("nan")
    return a, my - a * mx
