# Sourced by the paper scripts: the checks and the progress line they all share.
# The caller sets $build and $quiet first; $script is its name for messages.
script=$(basename "$0" .sh)
bccvol="$build/bccvol"
[ -x "$bccvol" ] || { echo "$script.sh: expected the bccvol binary at $bccvol (run make first)" >&2; exit 1; }

# Exit 77 (ctest: skipped) when no GL context can be made with --gl=$1.
require_gl() {
  "$bccvol" info --gl="$1" >/dev/null 2>&1 ||
    { echo "$script.sh: skipped: no OpenGL context ($("$bccvol" info --gl="$1" 2>&1 | head -1))" >&2; exit 77; }
}

step() { [ "$quiet" = 1 ] || echo "$script: $*" >&2; }
