#!/bin/sh
# The resistance of the near-contact references at gaps below those of run_all.sh, for the check of
# the lubrication asymptotics (tests/verification/lubrication_test.cpp): (a) a disk next to the wall
# and (b) the pair, gaps 0.05, 0.02 and 0.01 R, levels 1-3, into results/ (their K_* lines are the
# resistance matrices). Single-threaded FreeFem++, about 5 minutes of CPU in all.
#   ./lubrication_gaps.sh [a|b ...]        (default: both)
set -e
cd "$(dirname "$0")"
mkdir -p results
what=${*:-"a b"}
for w in $what; do
  case $w in
    a) for g in 0.05 0.02 0.01; do for L in 1 2 3; do
         FreeFem++ -nw a_wall.edp -level $L -gap $g -out results/a_gap${g}_L$L.txt | grep '^RESULT'
       done; done ;;
    b) for g in 0.05 0.02 0.01; do for L in 1 2 3; do
         FreeFem++ -nw b_pair.edp -level $L -gap $g -out results/b_gap${g}_L$L.txt | grep '^RESULT'
       done; done ;;
  esac
done
