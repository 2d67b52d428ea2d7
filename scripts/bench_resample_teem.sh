#!/usr/bin/env bash
# make bench, resampling (issue 12): `bccvol resample` side by side with `teem-unu resample`
# on the CT head upsampled 1.5x per axis, trilinear (unu -k tent) and cubic B-spline
# (-k cubic:1,0), NRRD in and out on both sides; then CC -> BCC at --samples-ratio 0.7
# against CC -> CC at the same ratio. Whole-process CPU (user+sys) and wall time, the two
# sides alternating, median of --rounds. Prints a report on stdout; exits 0 with a
# "skipped" line when teem-unu or the CT head is missing.
#
# Node centring: bccvol's CC lattice of n samples over [a, b] puts x_i = a + i (b-a)/(n-1),
# i.e. samples on the box's corners, which is unu's node centring (-c node) with the same
# spacing and origin; both sides get unu's output sizes, so they sample the same world
# points (the agreement check below would show a shift).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
data="$root/datasets/data/ct-head.nhdr"
rounds=5
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    *) echo "bench_resample_teem.sh: unknown argument '$1' (expected --build DIR, --data FILE.nhdr, --rounds N)" >&2; exit 2 ;;
  esac
done
quiet=1
. "$here/common.sh"
echo "resample against teem-unu (whole process, median of $rounds alternating rounds):"
if ! command -v teem-unu >/dev/null; then
  echo "  skipped: teem-unu not found (Debian package teem-apps)"
  exit 0
fi
data=$(ct_head "$data")
[ -f "$data" ] || { echo "  skipped: no volume at $data (datasets/fetch-ct-head.sh fetches the CT head)"; exit 0; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Flags a later bccvol may require to reconstruct raw samples with a non-interpolating
# kernel and to point-sample: added only where this binary has them.
help=$("$bccvol" resample --help)
extra=()
if grep -q -- '--force' <<<"$help"; then extra+=(--force); fi
if grep -q -- '--filter' <<<"$help"; then extra+=(--filter point); fi

# timed NAME OUTPUT CMD...: runs CMD, appends "NAME user sys wall" (seconds) to $tmp/times.
# OUTPUT is removed first, so that no run pays for deleting the last run's file.
timed() {
  local TIMEFORMAT="$1 %3U %3S %3R"
  rm -f "$2"
  shift 2
  { time "$@" >/dev/null 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }; } 2>>"$tmp/times"
}

# unu first, once, untimed: its output sizes are the target size on both sides.
teem-unu resample -i "$data" -s x1.5 x1.5 x1.5 -k tent -c node -t float -o "$tmp/probe.nrrd"
size=$(sed -n 's/^sizes: //p' "$tmp/probe.nrrd" | head -1 | tr ' ' x)
echo "  $(basename "$data") -> cc $size float; bccvol flags: ${extra[*]:-(none)}"

for r in $(seq "$rounds"); do
  for job in tent:cc-trilinear cubic:1,0:cc-tricubic; do
    unu_k=${job%:*} bcc_k=${job##*:}
    timed "bccvol.$bcc_k" "$tmp/b.$bcc_k.nrrd" "$bccvol" resample "$data" --kernel "$bcc_k" "${extra[@]}" --lattice cc --size "$size" \
      -o "$tmp/b.$bcc_k.nrrd" -q
    timed "unu.$bcc_k" "$tmp/u.$bcc_k.nrrd" teem-unu resample -i "$data" -s x1.5 x1.5 x1.5 -k "$unu_k" -c node -t float \
      -o "$tmp/u.$bcc_k.nrrd"
  done
done
# Agreement: the value range through bccvol's reader, the largest difference through Teem's.
for k in cc-trilinear cc-tricubic; do
  d=$(teem-unu 2op - "$tmp/b.$k.nrrd" "$tmp/u.$k.nrrd" -t double | teem-unu 1op abs | teem-unu minmax - |
      sed -n 's/^max: //p')
  echo "diff.$k $d $("$bccvol" info --json "$tmp/u.$k.nrrd" | tr -d '\n')" >>"$tmp/diffs"
done

# CC -> BCC at --samples-ratio 0.7 against CC -> CC at the same ratio (VDB out on both sides).
for r in $(seq "$rounds"); do
  for lat in bcc cc; do
    timed "$lat.ratio" "$tmp/$lat.vdb" "$bccvol" resample "$data" --kernel cc-tricubic "${extra[@]}" --lattice "$lat" \
      --samples-ratio 0.7 -o "$tmp/$lat.vdb" -q
  done
done
for lat in bcc cc; do echo "count.$lat $("$bccvol" info --json "$tmp/$lat.vdb" | tr -d '\n')" >>"$tmp/diffs"; done

python3 - "$tmp/times" "$tmp/diffs" <<'PY'
import json, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    name, u, s, w = line.split()
    runs.setdefault(name, []).append((float(u) + float(s), float(w)))
def med(name, i):
    return statistics.median(r[i] for r in runs[name])
info = {}
for line in open(sys.argv[2]):
    key, rest = line.split(" ", 1)
    if key.startswith("diff."):
        d, js = rest.split(" ", 1)
        info[key] = (float(d), json.loads(js))
    else:
        info[key] = json.loads(rest)
print("  %-13s %10s %8s %6s %12s %9s %6s  %s" % ("kernel", "bccvol cpu", "unu cpu", "ratio", "bccvol wall", "unu wall",
                                                "ratio", "max |diff| / range"))
for k, unu_k in (("cc-trilinear", "tent"), ("cc-tricubic", "cubic:1,0")):
    bc, uc, bw, uw = med("bccvol." + k, 0), med("unu." + k, 0), med("bccvol." + k, 1), med("unu." + k, 1)
    d, u = info["diff." + k]
    rel = d / (u["max"] - u["min"])
    print("  %-13s %8.3f s %6.3f s %5.2fx %10.3f s %7.3f s %5.2fx  %.2e %s (unu -k %s)" %
          (k, bc, uc, bc / uc, bw, uw, bw / uw, rel, "ok" if rel <= 1e-4 else "FAIL (expected <= 1e-4)", unu_k))
print("  targets: bccvol <= 1.0x unu's CPU time, <= 0.6x its wall time; outputs within 1e-4 of the range")
b, c = info["count.bcc"], info["count.cc"]
bc, cc, bw, cw = med("bcc.ratio", 0), med("cc.ratio", 0), med("bcc.ratio", 1), med("cc.ratio", 1)
print("  cc-tricubic --samples-ratio 0.7, .vdb out: bcc %s (%d samples) %.3f s cpu %.3f s wall; cc %s (%d samples) "
      "%.3f s cpu %.3f s wall; bcc/cc per sample: cpu %.2fx, wall %.2fx (goal <= 1.0x)" %
      (b["size"], b["samples"], bc, bw, c["size"], c["samples"], cc, cw,
       (bc / b["samples"]) / (cc / c["samples"]), (bw / b["samples"]) / (cw / c["samples"])))
PY
