#!/usr/bin/env bash
# A real CT volume standing in for the paper's carp: the head CT shipped in Debian's
# invesalius-examples package (downloaded with apt-get download, not installed).
# The volume is the raw int16 little-endian matrix.dat, 256x256x108, spacing
# 0.957x0.957x1.5 mm, inside the gzipped tar Cranium.inv3. Writes
# datasets/data/ct-head.raw and its detached NRRD header ct-head.nhdr.
#
# Your own scan instead: any CC NRRD (.nrrd / .nhdr) works wherever ct-head.nhdr does,
# e.g. scripts pass --ct FILE; a raw file needs --dims/--type/--spacing in bccvol resample.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
data="${1:-$here/data}"
sha=d87fd5e6aaf2c4fdf4f3fe28ee3335192fc2464ed8e9682fc78530cb837938da
mkdir -p "$data"
if [ -f "$data/ct-head.raw" ] && echo "$sha  $data/ct-head.raw" | sha256sum -c --quiet 2>/dev/null; then
  echo "fetch-ct-head: $data/ct-head.nhdr is already there"
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "fetch-ct-head: downloading Debian package invesalius-examples (about 18 MB)" >&2
(cd "$work" && apt-get download invesalius-examples >/dev/null 2>"$work/apt.err") || {
  echo "fetch-ct-head: apt-get download invesalius-examples failed: $(tail -1 "$work/apt.err")" >&2
  echo "  (run 'apt-get update' first, or give your own scan as a NRRD)" >&2
  exit 1
}
dpkg -x "$work"/invesalius-examples_*.deb "$work/pkg"
inv=$(find "$work/pkg" -name Cranium.inv3 | head -1)
[ -n "$inv" ] || { echo "fetch-ct-head: expected Cranium.inv3 in the package, found none" >&2; exit 1; }
tar -xzf "$inv" -C "$work" --wildcards '*/matrix.dat'
m=$(find "$work" -name matrix.dat | head -1)
echo "$sha  $m" | sha256sum -c --quiet || { echo "fetch-ct-head: matrix.dat SHA-256 mismatch (expected $sha)" >&2; exit 1; }
mv "$m" "$data/ct-head.raw.tmp" && mv "$data/ct-head.raw.tmp" "$data/ct-head.raw"
cat > "$data/ct-head.nhdr.tmp" <<'NHDR'
NRRD0004
# Head CT (ProMED CT 0051) from Debian's invesalius-examples, Cranium.inv3/matrix.dat
type: int16
dimension: 3
sizes: 256 256 108
spacings: 0.9570312 0.9570312 1.5
encoding: raw
endian: little
data file: ct-head.raw
NHDR
mv "$data/ct-head.nhdr.tmp" "$data/ct-head.nhdr"
echo "fetch-ct-head: wrote $data/ct-head.nhdr (+ ct-head.raw, SHA-256 verified)"
