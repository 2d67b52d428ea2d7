#!/usr/bin/env bash
# Marschner-Lobb at the paper's sizes: CC 40^3; BCC 28x28x56 (Tables 2-3, Figures 7-8);
# BCC 31x31x62 (Table 4). Usage: datasets/ml.sh [OUT_DIR] [--pad P] [--build DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out="$here/data"
pad=4
build="$here/../build"
while [ $# -gt 0 ]; do
  case "$1" in
    --pad) pad=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    -*) echo "ml.sh: unknown option '$1' (expected --pad P, --build DIR)" >&2; exit 2 ;;
    *) out=$1; shift ;;
  esac
done
mkdir -p "$out"
b="$build/bccvol"
"$b" resample --function ml --lattice cc --size 40 --pad "$pad" -q -o "$out/ml-cc40.vdb"
"$b" resample --function ml --lattice bcc --size 28x28x56 --pad "$pad" -q -o "$out/ml-bcc28.vdb"
"$b" resample --function ml --lattice bcc --size 31x31x62 --pad "$pad" -q -o "$out/ml-bcc31.vdb"
echo "ml.sh: wrote $out/ml-cc40.vdb, ml-bcc28.vdb, ml-bcc31.vdb (pad $pad)"
