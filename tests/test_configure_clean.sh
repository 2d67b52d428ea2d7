#!/usr/bin/env bash
# A fresh configure prints nothing a newcomer would read as a broken install: no CMake
# warning or error and no imported target pointing at a missing file. (The one line it
# may print, "COMPONENT = openvdb", is a debug message() in Debian's FindOpenVDB.cmake.)
set -u
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$(cmake -S "$src" -B "$tmp" 2>&1)
rc=$?
bad=$(printf '%s\n' "$out" | grep -E 'CMake (Warning|Error)|does not exist|Could NOT find' || true)
if [ $rc -ne 0 ] || [ -n "$bad" ]; then
  printf 'configure (exit %d) printed:\n%s\n' "$rc" "${bad:-$out}" >&2
  exit 1
fi
echo "configure clean"
