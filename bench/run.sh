#!/usr/bin/env bash
# make bench: builds Release in BUILD (default build) and times the solver on the paper-size
# benchmark cases, the optimized path (solver.reuse: auto) against the plain pipeline
# (solver.reuse: none, everything from scratch every step), in the same run. Writes
# bench/results/<case>-<mode>.{txt,json} and bench/results/summary.{txt,json}, prints the table.
#   bash bench/run.sh [BUILD]
#   BENCH_CASES="bench-450"  BENCH_THREADS=1  BENCH_SCALING=1 (also the scaling series, optimized
#   path, 2 warm-up + BENCH_SCALING_STEPS measured steps)
set -euo pipefail
BUILD=${1:-build}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$HERE")
RESULTS="$HERE/results"
CASES=${BENCH_CASES:-"bench-450 bench-450-walls bench-450-carreau"}
THREADS=${BENCH_THREADS:-2}
cd "$ROOT"
[ -f "$BUILD/build.ninja" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "${JOBS:-2}" --target moldfill >/dev/null
mkdir -p "$RESULTS"
WORK=$(mktemp -d /tmp/moldfill-bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT

# run NAME CASE [--set ...]: one run, its log reduced to bench/results/NAME.{txt,json}
run() {
  local name=$1 case=$2
  shift 2
  echo "== $name: $case $* (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  /usr/bin/time -f "%M" -o "$WORK/$name.rss" "./$BUILD/moldfill" run "$case" -o "$WORK/$name" --overwrite \
    --quiet --threads "$THREADS" "$@" >/dev/null
  python3 "$HERE/reduce.py" "$WORK/$name" "$(cat "$WORK/$name.rss")" "$name" "$case $*" \
    "$(cut -d' ' -f1-3 /proc/loadavg)" "$RESULTS/$name"
}

for c in $CASES; do
  run "$c-optimized" "$c"
  if [ "$c" = bench-450 ]; then
    # the thermal cost (docs/method.md §7): the same mold with the energy equation, viscous heating
    # and the temperature shift, right after the isothermal run (target: at most 1.3 x its step)
    run bench-450-thermal bench-450 --set thermal.peclet=1000 --set thermal.brinkman=0.1 \
      --set thermal.shift.model=exponential --set thermal.shift.b=3
  fi
  run "$c-plain" "$c" --set solver.reuse=none
done
if [ "${BENCH_SCALING:-0}" = 1 ]; then
  S=${BENCH_SCALING_STEPS:-10}
  end() { python3 -c "print(($S + 2) * 0.0025)"; }
  T="--set time.end=$(end) --set output.interval=$(end)"
  run scale-200x20-R0.05-112 bench-450 $T --set mesh.nx=200 --set mesh.ny=20 --set particles.radius=0.05 \
    --set particles.random.count=112 --set particles.random.min_gap=0.01
  run scale-400x40-R0.025-450 bench-450 $T
  run scale-800x80-R0.0125-1800 bench-450 $T --set mesh.nx=800 --set mesh.ny=80 --set particles.radius=0.0125 \
    --set particles.random.count=1800 --set particles.random.min_gap=0.0025
  for n in 0 225 900; do
    if [ $n = 0 ]; then
      run scale-400x40-0 bench-450 $T --set particles.random=null
    else
      run scale-400x40-R0.025-$n bench-450 $T --set particles.random.count=$n
    fi
  done
  # the same two series on the paper cases' graded rows (bench-450-walls: wall rows R/5, 8 points,
  # lubrication), the mesh series with R, the wall rows and the rows scaled together
  run scale-walls-200x41-R0.05-112 bench-450-walls $T --set mesh.nx=200 --set mesh.ny=41 \
    --set mesh.wall_cell=0.01 --set particles.radius=0.05 --set particles.random.count=112 \
    --set particles.random.min_gap=0.01
  run scale-walls-400x82-R0.025-450 bench-450-walls $T
  run scale-walls-800x164-R0.0125-1800 bench-450-walls $T --set mesh.nx=800 --set mesh.ny=164 \
    --set mesh.wall_cell=0.0025 --set particles.radius=0.0125 --set particles.random.count=1800 \
    --set particles.random.min_gap=0.0025
  for n in 0 225 900; do
    if [ $n = 0 ]; then
      run scale-walls-400x82-0 bench-450-walls $T --set particles.random=null
    else
      run scale-walls-400x82-R0.025-$n bench-450-walls $T --set particles.random.count=$n
    fi
  done
fi
python3 "$HERE/reduce.py" --table "$RESULTS" | tee "$RESULTS/summary.txt"
