#!/usr/bin/env bash
# The material length against mesh resolution (issue 19): bench_length's fixed hit on spot at
# 5k-40k tets, 11 seeds, with and without a length.
#  - glass, 0.5 m, a 5 m drop's hit: no length (glass's own 0.09 mm is under every tet, so this is
#    also the preset), 0.045 m and 0.06 m;
#  - the same at 25 m with Gc 200 J/m^2, where the averaged tension passes the strength and the
#    budgets do not bind, for the piece count;
#  - concrete, 2 m, a 3 m drop's hit: no length, and the preset's 0.18 m.
# Writes bench/results/length.csv and length.txt (the tables and each run's JSON line). A few
# minutes on 2 shared cores.
#   bash bench/length.sh [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-$(dirname "$here")/build}
results="$here/results"
bench="$build/bench/bench_length"
rm -f "$results/length.csv"
{
  echo "# bash bench/length.sh ($(date -u +%Y-%m-%d), $(nproc) cores)"
  "$bench" --seeds 11 --height 5 --lengths 0,0.045,0.06 --csv "$results/length.csv"
  "$bench" --seeds 11 --height 25 --Gc 200 --lengths 0,0.045,0.06 --csv "$results/length.csv"
  "$bench" --seeds 11 --material concrete --size 2 --height 3 --lengths 0,0.179 --csv "$results/length.csv"
} | tee "$results/length.txt"
