#!/usr/bin/env bash
# Stability where methods fail (Finkbeiner et al. 2010, §2, §4.2 and §6's regularizer):
#  1. the coset-alternating BCC example, every BCC kernel on the samples and (where it
#     needs one) prefiltered: each reproduces the oscillation or a constant as its
#     alternating trait in the registry says (the paper's: box splines oscillate, BCC
#     B-splines give a constant; the quartic box spline, whose spectrum vanishes there, too);
#  2. epsilon (the kernels with a default epsilon, e.g. the BCC B-splines) and lambda (every
#     prefiltered kernel) against white noise on Marschner-Lobb: L2 error against the clean
#     function, and the prefilter's noise gain;
#  3. the periodic prefilter's boundary error: eval --profile at pad 0 and 4 against a
#     pad-16 reference (same points), related to min|G|;
#  4. the loss of storing the coefficients as float32 (bccvol-float32-loss);
#  5. quasi-interpolation (prefilter --method quasi) against the exact prefilter, for every
#     kernel with a quasi filter and each of its filters: error (Table 4's layout, pad 0 and
#     4), noise gain (sqrt of the sum of squared taps, and measured by bccvol-bench-quasi),
#     the noise that reaches the reconstruction (its rows in section 2's runs), boundary
#     spread (its rows in section 3's runs) and time and peak memory (bccvol-bench-quasi).
# Every number in results/stability.{md,csv} comes from the runs in stability.jsonl.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build="$root/build"
out="$root/results"
quick=0
quiet=0
usage() { echo "usage: $0 [--build DIR] [--out DIR] [--quick] [--quiet]"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "stability.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
. "$here/common.sh"
loss="$build/bccvol-float32-loss"
[ -x "$loss" ] || { echo "stability.sh: expected $loss (build the bccvol-float32-loss target)" >&2; exit 1; }
bench_quasi="$build/bccvol-bench-quasi"
[ -x "$bench_quasi" ] || { echo "stability.sh: expected $bench_quasi (build the bccvol-bench-quasi target)" >&2; exit 1; }
load_lattices

# Full: the paper's Table 4 sizes and point count. Quick (the test): the same sections with
# fewer settings on small lattices, in seconds.
if [ "$quick" = 1 ]; then
  cc=16 bcc=12x12x24 samples=3000 bins=8
  sigmas="0 0.05" epsilons="0.001 0.01 0.1" lambdas="0 1e-6 1e-4 1e-3 1e-2 1e-1"
  quasi_size=32x32x64 quasi_noise=24x24x48 quasi_rounds=1
else
  cc=40 bcc=31x31x62 samples=100000 bins=40
  sigmas="0 0.01 0.05 0.1" epsilons="0.0001 0.0003 0.001 0.003 0.01 0.03 0.1 0.3"
  lambdas="0 1e-6 1e-5 1e-4 1e-3 3e-3 1e-2 3e-2 1e-1"
  quasi_size=203x203x406 quasi_noise=31x31x62 quasi_rounds=5
fi
seed=1        # eval points
noise_seed=7  # the noise
# From the registry: the kernels that need a prefilter (lambda sweep, boundary), those whose
# prefilter needs an epsilon (epsilon sweep), every BCC kernel (alternating example) and
# the BCC ones that need a prefilter.
prefiltered=$(kernels --where interpolating=false)
with_epsilon=$(kernels --where default_epsilon!=0)
bcc_all=$(kernels --where lattice=bcc)
bcc_prefiltered=$(kernels --where lattice=bcc --where interpolating=false)
# The kernels with a quasi-interpolation filter, a line each: "KERNEL FILTER,FILTER...".
quasi_rows=$(kernels --where quasi_filters!= name quasi_filters)
# for_quasi CMD...: CMD ... KERNEL FILTER for every such kernel and each of its filters.
for_quasi() {
  local k fs f
  while read -r k fs; do
    [ -n "$k" ] || continue
    for f in ${fs//,/ }; do "$@" "$k" "$f"; done
  done <<< "$quasi_rows"
}

mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
jsonl="$out/stability.jsonl.tmp"
: > "$jsonl"
# emit SECTION FIELDS...: one JSON line; FIELDS are '"key": value' (values already JSON).
emit() {
  local s=$1; shift
  local IFS=,
  echo "{\"section\": \"$s\", $*}" >> "$jsonl"
}
vol_for() { by_lattice "$1" "$2/cc.vdb" "$2/bcc.vdb"; }
report() { "$bccvol" prefilter "$1" --kernel "$2" "${@:3}" --report --json; }
# The paper's periodic FFT prefilter (bccvol's default extends the faces instead): this study
# measures what the periodic one does at the boundary.
fft=(--boundary periodic)
eval_json() { "$bccvol" eval "$1" --kernel "$2" --function ml --samples "$samples" --seed "$seed" "${@:3}" --json; }

# ---- 1. the alternating example ---------------------------------------------------------
# BCC 8x8x16 over [-1,1]^3; the points (alternating_points.py) are interior, so that no
# kernel reaches the clamped edge (the pattern is the same there anyway).
step "alternating example: BCC 8x8x16, primary 1, secondary 0"
alt="$tmp/alt.vdb"
"$bccvol" resample --pattern coset-alternating --lattice bcc --size 8x8x16 -q -o "$alt"
python3 "$here/alternating_points.py" --bccvol "$bccvol" --volume "$alt" --points "$tmp/alt_points.txt" >> "$jsonl"
alt_run() {  # kernel file extra-fields [--force]
  local v
  v=$("$bccvol" eval "$2" --kernel "$1" --at "$tmp/alt_points.txt" ${4:-} | awk '{printf "%s%s", (NR > 1 ? ", " : ""), $4}')
  emit alternating "\"kernel\": \"$1\"" "$3" "\"values\": [$v]"
}
for k in $bcc_all; do
  # --force: the samples as they are, whether k interpolates or not (the paper's point)
  alt_run $k "$alt" '"coefficients": "samples"' --force
done
for k in $bcc_prefiltered; do
  "$bccvol" prefilter "$alt" --kernel $k "${fft[@]}" -q -o "$tmp/alt-$k.vdb"  # the default epsilon
  alt_run $k "$tmp/alt-$k.vdb" "\"coefficients\": \"prefiltered\", \"report\": $(report "$alt" $k "${fft[@]}")"
done

# ---- 2. epsilon and lambda against noise --------------------------------------------------
sweep_run() {  # kernel sweep-name prefilter-options...; in folder $d at noise $s
  local k=$1 name=$2; shift 2
  "$bccvol" prefilter "$(vol_for $k "$d")" --kernel $k "${fft[@]}" "$@" -q -o "$d/p.vdb"
  emit sweep "\"sweep\": \"$name\"" "\"sigma\": $s" "\"report\": $(report "$(vol_for $k "$d")" $k "${fft[@]}" "$@")" \
    "\"eval\": $(eval_json "$d/p.vdb" $k)"
}
quasi_sweep() {  # kernel filter; in folder $d at noise $s
  local q=(--method quasi --filter $2)
  "$bccvol" prefilter "$(vol_for $1 "$d")" --kernel $1 "${q[@]}" -q -o "$d/p.vdb"
  emit sweep "\"sweep\": \"quasi\"" "\"sigma\": $s" "\"report\": $(report "$(vol_for $1 "$d")" $1 "${q[@]}")" \
    "\"eval\": $(eval_json "$d/p.vdb" $1)"
}
step "noise sweep: ML CC $cc / BCC $bcc, pad 4, sigma $sigmas, $samples points"
for s in $sigmas; do
  d="$tmp/noise-$s"
  mkdir -p "$d"
  "$bccvol" resample --function ml --lattice cc --size $cc --pad 4 --noise $s --seed $noise_seed -q -o "$d/cc.vdb"
  "$bccvol" resample --function ml --lattice bcc --size $bcc --pad 4 --noise $s --seed $noise_seed -q -o "$d/bcc.vdb"
  for k in $prefiltered; do
    step "  sigma $s: $k on the samples, then lambda $lambdas"
    emit sweep "\"sweep\": \"samples\"" "\"sigma\": $s" "\"eval\": $(eval_json "$(vol_for $k "$d")" $k --force)"
    for l in $lambdas; do sweep_run $k lambda --lambda $l; done
  done
  for k in $with_epsilon; do
    step "  sigma $s: $k, epsilon $epsilons"
    for e in $epsilons; do sweep_run $k epsilon --epsilon $e; done
  done
  for_quasi quasi_sweep
done

# ---- 3. the boundary ----------------------------------------------------------------------
# The function's own error depends on where a point is (ML's local frequency grows with the
# distance from the z axis, so points near the centre reconstruct better whatever the
# boundary), so the spread is read against a reference at the same points: pad 16, where
# every kernel's wrap-around error has died out inside the pad (pad 16 and 32 agree to 1e-5).
quasi_boundary() {  # kernel filter; in folder $d at pad $pad
  local q=(--method quasi --filter $2)
  "$bccvol" prefilter "$(vol_for $1 "$d")" --kernel $1 "${q[@]}" -q -o "$d/p.vdb"
  emit boundary "\"pad\": $pad" "\"method\": \"quasi:$2\"" "\"report\": $(report "$(vol_for $1 "$d")" $1 "${q[@]}")" \
    "\"eval\": $(eval_json "$d/p.vdb" $1 --profile $bins)" \
    "\"lattice_step\": $("$bccvol" info "$d/p.vdb" --json | python3 "$here/json_get.py" step_x)"
}
for pad in 0 4 16; do
  step "boundary: pad $pad, eval --profile $bins"
  d="$tmp/pad-$pad"
  mkdir -p "$d"
  "$bccvol" resample --function ml --lattice cc --size $cc --pad $pad -q -o "$d/cc.vdb"
  "$bccvol" resample --function ml --lattice bcc --size $bcc --pad $pad -q -o "$d/bcc.vdb"
  for k in $prefiltered; do
    "$bccvol" prefilter "$(vol_for $k "$d")" --kernel $k "${fft[@]}" -q -o "$d/p.vdb"
    # lattice_step: bccvol info's step (BCC: of the doubled grid), for the spread in samples.
    emit boundary "\"pad\": $pad" "\"report\": $(report "$(vol_for $k "$d")" $k "${fft[@]}")" \
      "\"eval\": $(eval_json "$d/p.vdb" $k --profile $bins)" \
      "\"lattice_step\": $("$bccvol" info "$d/p.vdb" --json | python3 "$here/json_get.py" step_x)"
  done
  for_quasi quasi_boundary
done

# ---- 4. float32 ---------------------------------------------------------------------------
step "float32 loss: bccvol-float32-loss --cc $cc --bcc $bcc --pad 4"
"$loss" --cc $cc --bcc $bcc --pad 4 --samples $samples --seed $seed --json | sed 's/^{/{"section": "float32", /' >> "$jsonl"

# ---- 5. quasi-interpolation ---------------------------------------------------------------
# Its error, noise and boundary rows were run in sections 2 and 3; here the samples as they
# are (Table 4's unprefiltered row, pads 0 and 4 of section 3), then noise gain, time and
# memory from bccvol-bench-quasi (one JSON line per kernel and method).
for pad in 0 4; do
  while read -r k fs; do
    [ -n "$k" ] || continue
    emit quasi-samples "\"pad\": $pad" "\"eval\": $(eval_json "$(vol_for $k "$tmp/pad-$pad")" $k --force)"
  done <<< "$quasi_rows"
done
step "quasi-interpolation: bccvol-bench-quasi --bcc $quasi_size --noise-size $quasi_noise --rounds $quasi_rounds"
"$bench_quasi" --bcc $quasi_size --noise-size $quasi_noise --rounds $quasi_rounds | sed 's/^{/{"section": "quasi", /' >> "$jsonl"

mv "$jsonl" "$out/stability.jsonl"
python3 "$here/format_stability.py" --runs "$out/stability.jsonl" --out "$out" --bccvol "$bccvol"
py=$(chart_python)
if [ -n "$py" ]; then
  "$py" "$here/charts.py" --results "$out" --only stability
else
  echo "stability: python3-matplotlib missing; chart skipped (make deps installs it)" >&2
fi
