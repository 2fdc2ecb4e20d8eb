#!/bin/bash
# Replaces each table between a pair of statements.md markers of docs/paper-comparison.md,
#   <!-- statements.md begins: docs/runs/ensembles/ENSEMBLE/statements.md, as written -->
#   ...
#   <!-- statements.md ends -->
# by the current file the begin marker names (a path from the repository root). Run from anywhere,
# after `analyze --ensemble`. The test PaperComparison.EmbedsTheCurrentStatementsTables fails while
# a copy and its file differ.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
doc="$root/docs/paper-comparison.md"
grep -q '^<!-- statements.md begins: [^,]*, as written -->$' "$doc" && grep -q '^<!-- statements.md ends -->$' "$doc" ||
  { echo "embed-statements: $doc lacks the statements.md markers" >&2; exit 1; }
while read -r table; do
  [ -f "$root/$table" ] || { echo "embed-statements: $doc names $table, which does not exist" >&2; exit 1; }
done < <(sed -n 's/^<!-- statements.md begins: \([^,]*\), as written -->$/\1/p' "$doc")
awk -v root="$root" '
  /^<!-- statements.md begins: [^,]*, as written -->$/ {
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
  /^<!-- statements.md ends -->$/ { skip = 0 }
  !skip { print }' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
