#!/usr/bin/env bash
# The face round trip of issue 20 on the CT head (too slow for make test: about a minute on
# 2 cores): the scan to BCC at 0.7 of its samples (pad 0, resample's defaults), prefiltered
# for bcc-quintic with each boundary, and back onto the scan's grid; then, over every scan
# sample, the RMSE of the whole volume against the interior's (farther than 5 samples from
# each face), per face, and the output's range against the input's. Exits 1 when the default
# boundary misses the issue's criterion: whole RMSE at most 1.15x the interior's, and no value
# outside the input's range by more than the interior's largest error
# (tests/test_prefilter_faces.cpp asserts the same on MRI-like data; docs/results/2026-12-25-faces2.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build="$(dirname "$here")/build"
ct=""
quiet=0
usage() { echo "usage: $0 [--build DIR] [--ct FILE.nhdr] [--boundaries 'reflect clamp periodic']"; }
boundaries="reflect clamp periodic"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --ct) ct=$2; shift 2 ;;
    --boundaries) boundaries=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
source "$here/common.sh"
ct=$(ct_head "$ct")
[ -f "$ct" ] || { echo "faces_ct.sh: expected the CT head at $ct (datasets/fetch-ct-head.sh)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bccvol" resample "$ct" --lattice bcc --samples-ratio 0.7 -q -o "$tmp/bcc.vdb"
outs=()
for b in $boundaries; do
  "$bccvol" prefilter "$tmp/bcc.vdb" --kernel bcc-quintic --boundary "$b" -q -o "$tmp/q-$b.vdb"
  "$bccvol" resample "$tmp/q-$b.vdb" --like "$ct" --output-type float32 -q -o "$tmp/back-$b.nrrd"
  outs+=("$b=$tmp/back-$b.nrrd")
done
/usr/bin/python3 "$here/faces_measure.py" "$ct" 5 "${outs[@]}"
