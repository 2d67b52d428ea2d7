#!/usr/bin/env bash
# The repository carries its own design: every design citation in the tree, "DESIGN.md §name"
# or a bare "§name" (name: the anchor of one of docs/DESIGN.md's "## Title" headings, as GitHub
# makes it: lower case, punctuation dropped, spaces as hyphens), must name a heading the design
# has, and none may cite a section by number ("DESIGN.md §5": sections move); every
# docs/NAME.md (or docs/results/NAME.md) a file names must exist, and no file may point outside
# the repository (the design and the paper used to live in a shared folder next to it): no path
# into a shared folder or another checkout, and no Markdown link in a document that leads
# out of the tree, to an absolute path, or to a file that is not there. Looks at the files git knows (tracked, and untracked but not ignored), or,
# without git, at every file outside the build and output folders.
#
# usage: tests/test_design_refs.sh [SOURCE_DIR]     (default: the folder above this script)
set -euo pipefail
src=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$src"
design=docs/DESIGN.md
self=tests/test_design_refs.sh
[ -f "$design" ] || { echo "test_design_refs: expected the design at $src/$design, found none" >&2; exit 1; }

files() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files -z --cached --others --exclude-standard
  else
    find . -path ./.git -prune -o -path ./build -prune -o -path './build-*' -prune -o -path ./results -prune \
         -o -path ./datasets/data -prune -o -type f -print0 | sed -z 's|^\./||'
  fi
}
# Every text file but this one (its comments show the patterns), one grep over them all.
search() {
  # -s: a file deleted but still tracked is no error; -I: binary files are skipped.
  files | grep -zvxF "$self" | xargs -0 -r grep -IsnoE "$1" || true
}

# Section names the design has: its "## Title" headings' anchors.
sections=$(grep -E '^## ' "$design" | sed -E 's/^## +//' | tr 'A-Z' 'a-z' | sed -E 's/[^a-z0-9 -]//g; s/ /-/g' | sort -u)
[ -n "$sections" ] || { echo "test_design_refs: $design has no '## Title' headings" >&2; exit 1; }

fail=0
cited=0
# By name: "§prefilter", "DESIGN.md §files and §lattices". A § before a letter is always the
# design's (the paper's sections are numbers: "paper §3.2").
while IFS= read -r hit; do
  file=${hit%%:*}
  rest=${hit#*:}
  line=${rest%%:*}
  name=${rest#*:}
  name=${name#§}
  [ "$name" = name ] && continue  # the placeholder the documents explain the form with
  cited=$((cited + 1))
  if ! grep -qx -- "$name" <<<"$sections"; then
    echo "$file:$line: '§$name' names no section of $design (it has: $(echo $sections))" >&2
    fail=1
  fi
done < <(search '§[a-z][a-z0-9-]*[a-z0-9]')

# By number: "DESIGN.md §4", "DESIGN §§2-3", "DESIGN.md, §5", "DESIGN.md section 2".
while IFS= read -r hit; do
  echo "$hit   <- cites the design by number; expected its section's name, one of: $(echo $sections)" >&2
  fail=1
done < <(search 'DESIGN(\.md)?`?,? *((§ *)+[0-9]|section +[0-9])')

# Paths out of the repository.
while IFS= read -r hit; do
  echo "$hit   <- refers to a path outside the repository" >&2
  fail=1
done < <(search '[.][.]/+shared|/work/(shared|main|wt)\b')

# Documents named by path: docs/formats.md, docs/results/2026-12-19-prefilter.md, ... A
# placeholder (docs/results/YYYY-MM-DD-topic.md) is a pattern, not a file.
docs_named=0
while IFS= read -r hit; do
  file=${hit%%:*}
  rest=${hit#*:}
  line=${rest%%:*}
  doc=${rest#*:}
  case "$doc" in *YYYY*) continue ;; esac
  docs_named=$((docs_named + 1))
  if [ ! -f "$doc" ]; then
    echo "$file:$line: names '$doc', which the repository lacks (docs/ has: $(cd docs && find . -name '*.md' | sed 's|^\./||' | sort | tr '\n' ' '))" >&2
    fail=1
  fi
done < <(search '\bdocs/[A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md')

# Markdown links in the documents (README.md, docs/**.md): a relative target must resolve
# inside the repository to something that exists; an absolute path or file:// never does.
links=0
root=$(pwd -P)
while IFS= read -r hit; do
  file=${hit%%:*}
  rest=${hit#*:}
  line=${rest%%:*}
  target=${rest#*:}
  target=${target#](}
  target=${target%)}
  target=${target%%#*}
  case "$target" in
    http://*|https://*|mailto:*|'') continue ;;
    file:*|/*) echo "$file:$line: links to '$target', outside the repository" >&2; fail=1; continue ;;
  esac
  links=$((links + 1))
  resolved=$(realpath -m "$(dirname "$file")/$target")
  case "$resolved/" in
    "$root"/*) [ -e "$resolved" ] || { echo "$file:$line: links to '$target', which does not exist" >&2; fail=1; } ;;
    *) echo "$file:$line: links to '$target', which leads out of the repository ($resolved)" >&2; fail=1 ;;
  esac
done < <(files | grep -zE '^(README\.md|docs/.*\.md)$' | xargs -0 -r grep -IsnoE '\]\([^) ]+\)' || true)

if [ "$cited" = 0 ]; then
  echo "test_design_refs: found no DESIGN.md citation at all; expected the code's '§name' comments" >&2
  exit 1
fi
[ "$fail" = 0 ] || exit 1
echo "test_design_refs: $cited citations, each names a section of $design; $docs_named names of docs/*.md, each a file; $links links in the documents, each inside the repository; no file refers outside it"
