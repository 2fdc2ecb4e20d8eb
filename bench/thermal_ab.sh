#!/usr/bin/env bash
# The thermal cost on bench-450 as interleaved A/B rounds (the machine is shared: read the ratios
# within a round): each round runs bench-450 isothermal with binary A, then bench-450 with the
# energy equation (the thermal row of make bench) with each binary given, and bench/reduce.py
# reduces every run; the table gives per binary the median over rounds of the median s/step, of the
# thermal stage and of the ratio thermal / isothermal (the isothermal run of the same round).
#   bash bench/thermal_ab.sh ROUNDS END BIN_A [BIN_B ...]   (END: time.end, e.g. 0.06 = 24 steps)
set -euo pipefail
ROUNDS=$1 END=$2
shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d /tmp/moldfill-thermal-ab.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
T=(--set "time.end=$END" --set "output.interval=$END")
TH=(--set thermal.peclet=1000 --set thermal.brinkman=0.1 --set thermal.shift.model=exponential
  --set thermal.shift.b=3)
one() {  # one NAME BIN [--set ...]
  local name=$1 bin=$2
  shift 2
  local load
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  "$bin" run bench-450 -o "$WORK/$name" --overwrite --quiet --threads 2 "${T[@]}" "$@" >/dev/null
  python3 "$HERE/reduce.py" "$WORK/$name" 0 "$name" "$bin $*" "$load" "$WORK/$name.r"
}
for r in $(seq "$ROUNDS"); do
  one "iso-$r" "$1"
  b=0
  for bin in "$@"; do
    b=$((b + 1))
    one "thermal-$b-$r" "$bin" "${TH[@]}"
  done
done
python3 - "$WORK" "$ROUNDS" "$@" <<'PY'
import json, statistics as S, sys
work, rounds, bins = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
fmt = lambda xs: " ".join("%.3f" % x for x in xs)
get = lambda n: json.load(open("%s/%s.r.json" % (work, n)))
R = range(1, rounds + 1)
iso = [get("iso-%d" % r) for r in R]
step = lambda runs: [d["median_s_per_step"] for d in runs]
print("%-30s %-40s %7s %9s  %-36s %6s" % ("run", "s/step, round by round", "median", "thermal", "/ isothermal, round by round", "median"))
print("%-30s %-40s %7.3f" % ("isothermal " + bins[0][-22:], fmt(step(iso)), S.median(step(iso))))
for b, name in enumerate(bins, 1):
    th = [get("thermal-%d-%d" % (b, r)) for r in R]
    ratio = [t / i for t, i in zip(step(th), step(iso))]
    print("%-30s %-40s %7.3f %9.3f  %-36s %6.3f" % ("thermal " + name[-22:], fmt(step(th)), S.median(step(th)),
          S.median(d["median_stages"]["thermal"] for d in th), fmt(ratio), S.median(ratio)))
names = ["iso-%d" % r for r in R] + ["thermal-%d-%d" % (b, r) for b in range(1, len(bins) + 1) for r in R]
print("load average (1 min) at the runs' starts:", " ".join(get(n)["load_average"].split()[0] for n in names))
PY
