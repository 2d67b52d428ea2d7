# Sourced by the paper scripts: the checks, the progress line and the registry lookups they
# all share. The caller sets $here (this folder), $build and $quiet first; $script is its
# name for messages.
script=$(basename "$0" .sh)
bccvol="$build/bccvol"
[ -x "$bccvol" ] || { echo "$script.sh: expected the bccvol binary at $bccvol (run make first)" >&2; exit 1; }

# Exit 77 (ctest: skipped) when no GL context can be made with --gl=$1.
require_gl() {
  "$bccvol" info --gl="$1" >/dev/null 2>&1 ||
    { echo "$script.sh: skipped: no OpenGL context ($("$bccvol" info --gl="$1" 2>&1 | head -1))" >&2; exit 77; }
}

step() { [ "$quiet" = 1 ] || echo "$script: $*" >&2; }

# ct_head [FILE]: FILE when one was given, else the CT head of datasets/, fetched first when
# it is missing (datasets/fetch-ct-head.sh; its messages go to stderr, a failed fetch leaves
# the path missing). Whether the path exists is the caller's check.
ct_head() {
  local data
  data="$(dirname "$here")/datasets/data"
  if [ -n "${1:-}" ] && [ "$1" != "$data/ct-head.nhdr" ]; then echo "$1"; return; fi
  [ -f "$data/ct-head.nhdr" ] || "$(dirname "$here")/datasets/fetch-ct-head.sh" "$data" >&2 || true
  echo "$data/ct-head.nhdr"
}

# kernels [--where KEY=VALUE]... [FIELD...]: the registry's kernels, one a line (kernels.py).
kernels() { python3 "$here/kernels.py" --bccvol "$bccvol" "$@"; }

# lattice_of[KERNEL] = cc | bcc, for every kernel of the registry.
declare -A lattice_of
load_lattices() {
  local k l
  while read -r k l; do lattice_of[$k]=$l; done < <(kernels name lattice)
  [ ${#lattice_of[@]} -gt 0 ] || { echo "$script.sh: bccvol kernels --json listed no kernel" >&2; exit 1; }
}
# by_lattice KERNEL CC-VALUE BCC-VALUE: the value for the kernel's lattice (after load_lattices).
by_lattice() {
  case ${lattice_of[$1]:-} in
    cc) echo "$2" ;;
    bcc) echo "$3" ;;
    *) echo "$script.sh: expected a kernel of the registry, got '$1'" >&2; return 1 ;;
  esac
}

# The python3 that has matplotlib (Debian's, under /usr/bin, which a python3 earlier on PATH
# may shadow); empty when none has.
chart_python() {
  local p
  for p in python3 /usr/bin/python3; do
    "$p" "$here/charts.py" --check 2>/dev/null && { echo "$p"; return; }
  done
  echo ""
}
