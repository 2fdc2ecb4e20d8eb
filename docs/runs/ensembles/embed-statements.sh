#!/bin/bash
# Replaces each table between a pair of statements.md markers of docs/paper-comparison.md,
#   <!-- statements.md begins: docs/runs/ensembles/ENSEMBLE/statements.md, as written -->
#   ...
#   <!-- statements.md ends -->
# by the current file the begin marker names (a path from the repository root). Run from anywhere,
# after `analyze --ensemble`. The test PaperComparison.EmbedsTheCurrentStatementsTables fails while
# a copy and its file differ. Markers that do not pair up leave the document as it was.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
doc="$root/docs/paper-comparison.md"
grep -q '^<!-- statements.md begins: [^,]*, as written -->$' "$doc" ||
  { echo "embed-statements: $doc lacks the statements.md markers" >&2; exit 1; }
tables="$(sed -n 's/^<!-- statements.md begins: \([^,]*\), as written -->$/\1/p' "$doc")"
for table in $tables; do
  [ -r "$root/$table" ] || { echo "embed-statements: $doc names $table, which is not a readable file" >&2; exit 1; }
done
if ! awk -v root="$root" '
  /^<!-- statements.md begins: [^,]*, as written -->$/ {
    if (skip) { print "embed-statements: line " NR ": a begin marker inside another pair" > "/dev/stderr"; bad = 1; exit 1 }
    print
    table = $0
    sub(/^<!-- statements.md begins: /, "", table)
    sub(/, as written -->$/, "", table)
    table = root "/" table
    while ((getline line < table) > 0) print line
    close(table)
    skip = 1
    next
  }
  /^<!-- statements.md ends -->$/ {
    if (!skip) { print "embed-statements: line " NR ": an end marker without a begin marker" > "/dev/stderr"; bad = 1; exit 1 }
    skip = 0
  }
  !skip { print }
  END { if (!bad && skip) { print "embed-statements: a begin marker without an end marker" > "/dev/stderr"; exit 1 } }' "$doc" > "$doc.tmp"; then
  rm -f "$doc.tmp"
  exit 1
fi
mv "$doc.tmp" "$doc"
