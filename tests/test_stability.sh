#!/usr/bin/env bash
# scripts/stability.sh --quick end to end: the files are well-formed, every section has its
# runs, and the verdicts the paper predicts hold when recomputed from the runs themselves
# (not read from the Markdown): box splines oscillate on the coset-alternating pattern and
# BCC B-splines give a constant; lambda > 0 lowers the noise gain monotonically; storing the
# coefficients as float32 changes the error by something nonzero and tiny.
set -euo pipefail
build=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$src/scripts/stability.sh" --build "$build" --out "$out" --quick --quiet > "$out/stdout.txt"
for f in stability.md stability.csv stability.jsonl; do [ -s "$out/$f" ] || { echo "missing $f" >&2; exit 1; }; done
grep -q "^# Stability where methods fail" "$out/stdout.txt"
for py in python3 /usr/bin/python3 ""; do
  [ -n "$py" ] && "$py" -c "import matplotlib" 2>/dev/null && break
done
if [ -n "$py" ]; then
  [ -s "$out/stability.png" ] && [ -s "$out/stability.svg" ] || { echo "chart missing" >&2; exit 1; }
else
  echo "test_stability: python3-matplotlib missing, chart not checked"
fi
python3 - "$out" "$build" <<'PY'
import csv, json, subprocess, sys
out = sys.argv[1]
registry = [json.loads(l) for l in subprocess.run([sys.argv[2] + "/bccvol", "kernels", "--json"], check=True,
                                                   capture_output=True, text=True).stdout.splitlines()]
runs = [json.loads(l) for l in open(out + "/stability.jsonl")]
by = {}
for r in runs:
    by.setdefault(r["section"], []).append(r)
assert set(by) == {"alternating-points", "alternating", "sweep", "boundary", "float32"}, sorted(by)

# 1. alternating: 5 kernels on the samples + 3 prefiltered
pts = by["alternating-points"][0]
cls = pts["classes"]
assert len(cls) == len(pts["points"]) == 12, pts
alt = by["alternating"]
assert len(alt) == 8, len(alt)
for r in alt:
    v = r["values"]
    assert len(v) == len(cls), r
    mean = lambda c: sum(x for x, k in zip(v, cls) if k == c) / cls.count(c)
    if r["kernel"] in ("bcc-trilinear", "bcc-tricubic"):
        assert max(v) - min(v) < 1e-9, ("BCC B-spline not constant", r)
    else:
        assert mean("primary") - mean("secondary") > 0.1, ("box spline does not oscillate", r)
    if r["kernel"] in ("bcc-linear",) or r["coefficients"] == "prefiltered" and r["kernel"] == "bcc-quintic":
        assert abs(mean("primary") - 1) < 1e-6 and abs(mean("secondary")) < 1e-6, ("interpolates 1/0", r)

# 2. sweeps: the noise gain falls strictly with lambda (and with epsilon), for every kernel,
# and does not depend on the noise (it is the filter's; equal to rounding, as the report sums
# in parallel); every setting was evaluated
sw = by["sweep"]
for name in ("lambda", "epsilon"):
    kernels = {r["eval"]["kernel"] for r in sw if r["sweep"] == name}
    assert kernels == ({"cc-tricubic", "bcc-quintic", "bcc-trilinear", "bcc-tricubic"} if name == "lambda"
                       else {"bcc-trilinear", "bcc-tricubic"}), (name, kernels)
    for k in kernels:
        rs = [r for r in sw if r["sweep"] == name and r["eval"]["kernel"] == k]
        gains = {}
        for r in rs:
            x = r["report"][name]
            g = gains.setdefault(x, r["report"]["noise_gain"])
            assert abs(g - r["report"]["noise_gain"]) <= 1e-12 * g, (k, x, g, r["report"]["noise_gain"])
            assert r["eval"]["coefficients"] == k and r["eval"]["pad"] == 4 and r["eval"]["l2_mean"] > 0, r
        xs = sorted(gains)
        assert len(xs) >= 3 and (name == "epsilon" or xs[0] == 0), (k, xs)
        g = [gains[x] for x in xs]
        assert all(a > b for a, b in zip(g, g[1:])), ("noise gain not strictly falling", name, k, list(zip(xs, g)))
assert {r["eval"]["kernel"] for r in sw if r["sweep"] == "samples"} == {"cc-tricubic", "bcc-quintic", "bcc-trilinear", "bcc-tricubic"}

# 3. boundary: each prefiltered kernel at pad 0, 4 and the reference 16, with a profile
br = by["boundary"]
assert sorted((r["eval"]["kernel"], r["pad"]) for r in br) == sorted(
    (k, p) for k in ("cc-tricubic", "bcc-quintic", "bcc-trilinear", "bcc-tricubic") for p in (0, 4, 16))
for r in br:
    prof = r["eval"]["profile"]
    assert sum(b["points"] for b in prof) == r["eval"]["samples"], r["eval"]["kernel"]
    assert prof[0]["distance_lo"] == 0 and abs(prof[-1]["distance_hi"] - 1) < 1e-12
    for key in ("min_G", "min_G_eff", "noise_gain", "condition"):
        assert key in r["report"], key

# 4. float32: nonzero and tiny
fl = by["float32"]
assert [r["kernel"] for r in fl] == [k["name"] for k in registry if not k["interpolating"]], fl
for r in fl:
    assert 0 < r["max_diff"] < 1e-5, r
    assert r["l2_difference"] != 0 and abs(r["l2_difference"]) < 1e-4 * r["l2_double"], r
    assert 0 < r["max_rounding"] <= r["max_coefficient"] * 2 ** -24 * 1.0001, r

# The files: the CSV is a table of numbers; the Markdown has every section and its verdicts,
# and the three the paper predicts hold.
rows = list(csv.DictReader(open(out + "/stability.csv")))
assert rows and all(float(r["value"]) == float(r["value"]) for r in rows)
assert {r["section"] for r in rows} >= {"alternating", "sweep-lambda", "sweep-epsilon", "sweep-samples", "boundary", "float32"}
md = open(out + "/stability.md").read()
for h in ("## 1. The alternating example", "## 2. Noise", "### Turn points", "## 3. The boundary", "## 4. Float32"):
    assert h in md, h
verdicts = [l for l in md.splitlines() if l.startswith("**Verdict:")]
assert len(verdicts) == 4, verdicts
for v in (verdicts[0], verdicts[1], verdicts[3]):
    assert v.startswith("**Verdict: holds**"), v
assert verdicts[2].startswith(("**Verdict: holds**", "**Verdict: does NOT hold everywhere**")), verdicts[2]
print("stability: %d runs checked, verdicts hold" % len(runs))
PY
