#!/usr/bin/env bash
# Mesh independence of the fracture (issue 19): the default body (0.5 m glass spot, first
# fracture only) dropped from 5 m in both engines at 5k, 10k, 20k and 40k target tets, 3 seeds.
# Writes bench/results/resolution.csv and the summary bench/results/resolution.txt (median pieces
# and E_S per engine and resolution, and the change per doubling). A few minutes on 2 shared cores.
#   bash bench/resolution.sh [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-$(dirname "$here")/build}
results="$here/results"
drop="$build/examples/drop_benchmark"
rm -f "$results/resolution.csv"
for tets in 5000 10000 20000 40000; do
  "$drop" --sweep height --from 5 --to 5 --steps 1 --tets "$tets" --engine both --max-depth 1 --seconds 1.8 --repeat 3 --jobs 2 \
    --csv "$results/resolution.part.csv" > /dev/null
  if [ -f "$results/resolution.csv" ]; then tail -n +2 "$results/resolution.part.csv" >> "$results/resolution.csv"
  else mv "$results/resolution.part.csv" "$results/resolution.csv"; fi
  rm -f "$results/resolution.part.csv"
done
/usr/bin/python3 - "$results" <<'PY' | tee "$results/resolution.txt"
import csv, os, statistics, sys
rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "resolution.csv"))))
print("# bash bench/resolution.sh: default body from 5 m, first fracture, 3 seeds per point")
for engine in ("bullet", "ode"):
    line, last = [], None
    for tets in sorted({int(r["tets"]) for r in rows if r["engine"] == engine}):
        sel = [r for r in rows if r["engine"] == engine and int(r["tets"]) == tets]
        p = statistics.median(float(r["pieces"]) for r in sel)
        e = statistics.median(float(r["strain_energy"]) for r in sel)
        change = "" if last is None else f" ({100 * (p / last - 1):+.0f}%)"
        line.append(f"{tets} tets: {p:.0f} pieces{change}, E_S {e:.1f} J")
        last = p
    print(f"{engine}: " + "; ".join(line))
PY
