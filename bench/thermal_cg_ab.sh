#!/usr/bin/env bash
# bench/thermal_cg_ab.sh OLD_BIN NEW_BIN [ROUNDS]: interleaved rounds of bench-450 isothermal (NEW), thermal
# (OLD) and thermal (NEW), `--threads 2`, 2 warm-up + 10 steps; prints the median s/step and the thermal stage.
O=$1; N=$2; R=${3:-2}; out=$(mktemp -d /tmp/thermal-ab.XXXXXX)
T="--set time.end=0.03 --set output.interval=0.03"
TH="--set thermal.peclet=1000 --set thermal.brinkman=0.1 --set thermal.shift.model=exponential --set thermal.shift.b=3"
for round in $(seq 1 $R); do
  for v in iso old new; do
    case $v in iso) $N run bench-450 -o $out/$v-$round --overwrite --quiet --threads 2 $T >/dev/null 2>&1;;
               old) $O run bench-450 -o $out/$v-$round --overwrite --quiet --threads 2 $T $TH >/dev/null 2>&1;;
               new) $N run bench-450 -o $out/$v-$round --overwrite --quiet --threads 2 $T $TH >/dev/null 2>&1;; esac
    python3 - $out/$v-$round $v $round <<'PY'
import csv,json,sys,statistics
d=sys.argv[1]; rows=[r for r in csv.DictReader(open(d+'/log.csv')) if 2<=int(r['step'])<12]
s=json.load(open(d+'/summary.json'))
print(sys.argv[2], 'round', sys.argv[3], 'median s/step %.3f'%statistics.median(float(r['seconds']) for r in rows), 'thermal stage %.3f'%s['seconds_per_step']['median_stages'].get('thermal',0), s.get('energy_solver',''), flush=True)
PY
  done
done
