#!/bin/sh
# Runs the references one after the other (single-threaded FreeFem++) into results/, then
# collects them into references.json and the tables of README.md:
#   ./run_all.sh [a|b|c|d ...]        (default: all)
set -e
cd "$(dirname "$0")"
mkdir -p results
what=${*:-"a c b d"}
for w in $what; do
  case $w in
    a) for g in 2 1 0.5 0.25 0.1 19; do for L in 1 2 3; do
         FreeFem++ -nw a_wall.edp -level $L -gap $g -out results/a_gap${g}_L$L.txt | grep '^RESULT'
       done; done ;;
    b) for g in 0.5 0.25 0.1; do for L in 1 2 3; do
         FreeFem++ -nw b_pair.edp -level $L -gap $g -out results/b_gap${g}_L$L.txt | grep '^RESULT'
       done; done ;;
    c) for L in 1 2 3; do
         FreeFem++ -nw c_torque.edp -level $L -out results/c_L$L.txt | grep '^RESULT'
       done ;;
    d) for L in 1 2 3; do
         FreeFem++ -nw d_many.edp -level $L -out results/d_L$L.txt | grep '^RESULT'
       done ;;
  esac
done
python3 collect.py
