#!/bin/bash
# Replaces the table between the statements.md markers of docs/paper-comparison.md by the current
# docs/runs/ensembles/paper-carreau/statements.md (run from anywhere, after `analyze --ensemble`).
# The test PaperComparison.EmbedsTheCurrentStatementsTable fails while the two differ.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
doc="$root/docs/paper-comparison.md"
table="$root/docs/runs/ensembles/paper-carreau/statements.md"
grep -q '^<!-- statements.md begins' "$doc" && grep -q '^<!-- statements.md ends -->' "$doc" ||
  { echo "embed-statements: $doc lacks the statements.md markers" >&2; exit 1; }
awk -v table="$table" '
  /^<!-- statements.md begins/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
  /^<!-- statements.md ends -->/ { skip = 0 }
  !skip { print }' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
