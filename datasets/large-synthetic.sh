#!/usr/bin/env bash
# A volume of the paper's mouse-embryo size class for the speed tables: CC 449x663x449
# (133.7 M samples) and BCC 321x474x642 (97.7 M). SYNTHETIC: Marschner-Lobb over a box
# stretched to that aspect ratio, not the OPT scan (which is not public). Generated
# straight from the function, one volume at a time: peak memory is about 3x the volume's
# float size (the samples, the VDB tree while writing), ~1.6 GB for the CC one.
# Usage: datasets/large-synthetic.sh [OUT_DIR] [--build DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out="$here/data"
build="$here/../build"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    -*) echo "large-synthetic.sh: unknown option '$1' (expected --build DIR)" >&2; exit 2 ;;
    *) out=$1; shift ;;
  esac
done
mkdir -p "$out"
b="$build/bccvol"
# y is the long axis: 663/449 of x and z.
box="-1 -1.4766 -1 1 1.4766 1"
"$b" resample --function ml --lattice bcc --size 321x474x642 --box "$box" -o "$out/large-bcc.vdb"
"$b" resample --function ml --lattice cc --size 449x663x449 --box "$box" -o "$out/large-cc.vdb"
echo "large-synthetic.sh: wrote $out/large-cc.vdb and large-bcc.vdb (synthetic, Marschner-Lobb)"
