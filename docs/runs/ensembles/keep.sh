#!/bin/sh
# Readies seed directories for a commit (README.md here, "Committing seeds"):
#   finished (summary.json present): particles.csv and figures/front_contours.csv gzipped (moldfill
#     reads TABLE.csv.gz where TABLE.csv is absent); checkpoints, figures/last_state.bin, the PNG
#     figures and any VTK output removed. What stays: case.yaml, summary.json, analysis.json (after
#     `moldfill analyze --ensemble`), front.csv, log.csv, probes.csv, wall_contacts.csv and the two .gz.
#   unfinished: every checkpoint but the newest removed (it is what the next run continues from),
#     and figures/last_state.bin (rewritten by the run).
# A seed whose run is still going (its .moldfill.lock is held) is left alone.
# Usage: docs/runs/ensembles/keep.sh docs/runs/ensembles/*/seed-*
set -eu
for d in "$@"; do
  [ -d "$d" ] || continue
  if [ -f "$d/.moldfill.lock" ] && ! flock -n "$d/.moldfill.lock" true; then
    echo "$d: running (pid $(cat "$d/.moldfill.lock")), left alone"; continue
  fi
  rm -f "$d/figures/last_state.bin"
  if [ -f "$d/summary.json" ]; then
    for t in particles.csv figures/front_contours.csv; do
      [ -f "$d/$t" ] && gzip -9 -n -f "$d/$t"
    done
    rm -rf "$d/checkpoints" "$d/fields" "$d/particles" "$d/fields.pvd" "$d/particles.pvd"
    rm -f "$d"/figures/*.png
    echo "$d: finished, packed ($(du -sh "$d" | cut -f1))"
  else
    newest=$(ls "$d"/checkpoints/checkpoint_*.h5 2>/dev/null | tail -1 || true)
    for c in "$d"/checkpoints/checkpoint_*.h5; do
      [ -f "$c" ] && [ "$c" != "$newest" ] && rm -f "$c"
    done
    echo "$d: unfinished, kept ${newest:-no checkpoint}"
  fi
done
