#!/bin/bash
# Replaces each table between a pair of statements.md markers of docs/paper-comparison.md,
#   <!-- statements.md begins: docs/runs/ensembles/ENSEMBLE/statements.md, as written -->
#   ...
#   <!-- statements.md ends -->
# by the current file the begin marker names (a path from the repository root). Run from anywhere,
# after `analyze --ensemble`. The test PaperComparison.EmbedsTheCurrentStatementsTables fails while
# a copy and its file differ. Markers that do not pair up, or name a file that cannot be read,
# leave the document as it was.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
doc="$root/docs/paper-comparison.md"
if ! awk -v root="$root" -v doc="$doc" '
  function fail(why) { print "embed-statements: " doc ": " why > "/dev/stderr"; bad = 1; exit 1 }
  /^<!-- statements.md begins: [^,]*, as written -->$/ {
    if (skip) fail("line " NR ": a begin marker inside another pair")
    print
    name = $0
    sub(/^<!-- statements.md begins: /, "", name)
    sub(/, as written -->$/, "", name)
    table = root "/" name
    if ((got = getline line < table) < 0) fail("line " NR " names " name ", which cannot be read")
    for (; got > 0; got = getline line < table) print line
    close(table)
    skip = 1
    pairs++
    next
  }
  /^<!-- statements.md ends -->$/ {
    if (!skip) fail("line " NR ": an end marker without a begin marker")
    skip = 0
  }
  !skip { print }
  END {
    if (bad) exit 1
    if (skip) fail("a begin marker without an end marker")
    if (!pairs) fail("no statements.md markers")
  }' "$doc" > "$doc.tmp"; then
  rm -f "$doc.tmp"
  exit 1
fi
mv "$doc.tmp" "$doc"
