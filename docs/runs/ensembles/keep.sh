#!/bin/sh
# Readies seed directories for a commit (README.md here, "Committing seeds"); run it after
# `moldfill analyze --ensemble DIR`, which reads what it keeps:
#   finished (summary.json present): particles.csv and figures/front_contours.csv gzipped (moldfill
#     reads TABLE.csv.gz where TABLE.csv is absent; the manifest names the .gz so that a rerun with
#     --overwrite replaces them); checkpoints, the PNG figures and any VTK output removed.
#     figures/last_state.bin stays: the shear-rate findings of `analyze` are read from it.
#   unfinished: every checkpoint but the newest removed (it is what the next run continues from),
#     and figures/last_state.bin (rewritten by the run).
# Each directory is packed while holding its lock (.moldfill.lock, as `moldfill run` does); a seed
# whose run is going (the lock held) is left alone, and a run cannot start while it is packed.
# Usage: docs/runs/ensembles/keep.sh docs/runs/ensembles/*/seed-*
set -eu
pack() {
  d=$1
  if [ -f "$d/summary.json" ]; then
    for t in particles.csv figures/front_contours.csv; do
      if [ -f "$d/$t" ]; then
        gzip -9 -n -f "$d/$t"
        if [ -f "$d/.moldfill-manifest" ] && ! grep -qx "$t.gz" "$d/.moldfill-manifest"; then
          echo "$t.gz" >> "$d/.moldfill-manifest"
        fi
      fi
    done
    rm -rf "$d/checkpoints" "$d/fields" "$d/particles" "$d/fields.pvd" "$d/particles.pvd"
    rm -f "$d"/figures/*.png
    echo "$d: finished, packed ($(du -sh "$d" | cut -f1))"
  else
    rm -f "$d/figures/last_state.bin"
    newest=$(ls "$d"/checkpoints/checkpoint_*.h5 2>/dev/null | tail -1 || true)
    for c in "$d"/checkpoints/checkpoint_*.h5; do
      if [ -f "$c" ] && [ "$c" != "$newest" ]; then rm -f "$c"; fi
    done
    echo "$d: unfinished, kept ${newest:-no checkpoint}"
  fi
}
for d in "$@"; do
  [ -d "$d" ] || continue
  exec 9>>"$d/.moldfill.lock"
  if flock -n 9; then
    pack "$d"
  else
    echo "$d: in use (a run, or an analysis, holds its lock), left alone"
  fi
  exec 9>&-
done
