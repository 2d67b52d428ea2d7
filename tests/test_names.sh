#!/usr/bin/env bash
# CTest splits a test name at ';' (a CMake list separator): the discovered test then asks
# Catch for a name that matches nothing, Catch runs nothing and exits 0, and ctest reports
# a pass. Every Catch test name must survive that trip.
set -u
# Catch2 v2 exits with the number of tests listed, so the status says nothing here.
names=$("$1" --list-test-names-only)
[ -n "$names" ] || { echo "cannot list the tests of $1" >&2; exit 1; }
bad=$(printf '%s\n' "$names" | grep -F ';' || true)
if [ -n "$bad" ]; then
  printf 'test names CTest cannot run as given:\n%s\n' "$bad" >&2
  exit 1
fi
echo "$(printf '%s\n' "$names" | grep -c .) test names, none CTest would cut"
