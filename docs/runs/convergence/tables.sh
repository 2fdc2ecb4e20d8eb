#!/bin/sh
# The two convergence tables of docs/paper-comparison.md, from the committed analyses at t = 4.
# base: the first full runs (binary f5e8a26, per-element rank rule), kept in pn-base / pc-base;
# "M16 (current)": the committed full runs of docs/runs/ (session 5's program) analysed at t = 4.
cd "$(dirname "$0")"
T="/usr/bin/env python3 table.py"
echo "Newtonian"
$T pn-base/analysis_t4.json "M16 (current)=pn-M16c/analysis_t4.json" "M16 (6de0055 rule)=pn-M16r/analysis_t4.json" \
   "h/2=pn-h2/analysis_t4.json" "Δt/2=pn-dt2/analysis_t4.json" "M8=pn-M8/analysis_t4.json" \
   "M32 (current)=pn-M32r/analysis_t4.json"
echo
echo "Carreau–Yasuda"
$T pc-base/analysis_t4.json "M16 (current)=pc-M16c/analysis_t4.json" "h/2=pc-h2/analysis_t4.json" \
   "Δt/2=pc-dt2/analysis_t4.json" "M8=pc-M8/analysis_t4.json" "M32 (current)=pc-M32/analysis_t4.json"
