#!/usr/bin/env bash
# bench/rank_ab.sh A_BIN B_BIN [ROUNDS] [OUTDIR]: interleaved A/B of two programs, bench-450 with 450 and
# with 900 particles, 2 warm-up + 10 steps each, `--threads 2`; prints the median s/step and the stages.
A=$1; B=$2; R=${3:-2}; out=${4:-$(mktemp -d /tmp/rank-ab.XXXXXX)}
T="--set time.end=0.03 --set output.interval=0.03"
mkdir -p $out
for round in $(seq 1 $R); do
  for pair in "A $A" "B $B"; do
    set -- $pair; tag=$1; bin=$2
    for n in 450 900; do
      $bin run bench-450 -o $out/$tag-$n-$round --overwrite --quiet --threads 2 $T --set particles.random.count=$n >/dev/null 2>&1
      python3 - $out/$tag-$n-$round $tag $n $round <<'PY'
import csv,json,sys,statistics
d=sys.argv[1]; rows=[r for r in csv.DictReader(open(d+'/log.csv')) if 2<=int(r['step'])<12]
s=json.load(open(d+'/summary.json'))
print(sys.argv[2], sys.argv[3], 'round', sys.argv[4], 'median s/step %.3f'%statistics.median(float(r['seconds']) for r in rows), 'stages', {k:round(v,3) for k,v in s['seconds_per_step']['median_stages'].items() if v>0}, 'dropped', s['dropped_points'], 'load', open('/proc/loadavg').read().split()[:3], flush=True)
PY
    done
  done
done
