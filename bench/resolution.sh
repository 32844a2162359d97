#!/usr/bin/env bash
# Mesh independence of the fracture in the engines (issue 19): first fracture only, both engines,
# at 5k, 10k, 20k and 40k target tets, 10 seeds per point, in two scenes:
#  - the default body (0.5 m glass spot) from 5 m: glass's material length (0.09 mm) is under
#    every tet, so nothing is averaged (resolution.csv);
#  - the same body with a 0.045 m material length (--length), from 25 m at Gc 200 J/m^2, where the
#    averaged tension passes the strength and the piece budget does not bind (resolution_length.csv).
# Writes the CSVs and the summary bench/results/resolution.txt (median pieces, E_S and the
# strength check's stress per engine and resolution, and the change per doubling). About 2
# minutes on 2 shared cores.
#   bash bench/resolution.sh [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-$(dirname "$here")/build}
results="$here/results"
drop="$build/examples/drop_benchmark"
series() {  # name, then drop_benchmark options
  local out="$results/$1.csv"
  shift
  rm -f "$out"
  for tets in 5000 10000 20000 40000; do
    "$drop" --sweep height --tets "$tets" --engine both --max-depth 1 --repeat 10 --jobs 2 --csv "$out.part" "$@" > /dev/null
    if [ -f "$out" ]; then tail -n +2 "$out.part" >> "$out"; else mv "$out.part" "$out"; fi
    rm -f "$out.part"
  done
}
series resolution --from 5 --to 5 --steps 1 --seconds 1.8
series resolution_length --from 25 --to 25 --steps 1 --seconds 2.6 --Gc 200 --length 0.045  # falls 2.26 s
/usr/bin/python3 - "$results" <<'PY' | tee "$results/resolution.txt"
import csv, os, statistics, sys
print("# bash bench/resolution.sh: first fracture, 10 seeds per point; median pieces, E_S and the strength check's stress")
for name, title in (("resolution", "default body from 5 m (no length: glass's is under the tets)"),
                    ("resolution_length", "material length 0.045 m, 25 m, Gc 200 J/m^2")):
    rows = list(csv.DictReader(open(os.path.join(sys.argv[1], name + ".csv"))))
    print(f"## {title}")
    for engine in ("bullet", "ode"):
        line, last = [], None
        for tets in sorted({int(r["tets"]) for r in rows if r["engine"] == engine}):
            sel = [r for r in rows if r["engine"] == engine and int(r["tets"]) == tets]
            p = statistics.median(float(r["pieces"]) for r in sel)
            e = statistics.median(float(r["strain_energy"]) for r in sel)
            s = statistics.median(float(r["max_principal_stress"]) for r in sel)
            change = "" if last is None else f" ({100 * (p / last - 1):+.0f}%)"
            line.append(f"{tets} tets: {p:.0f} pieces{change}, E_S {e:.1f} J, {s * 1e-6:.1f} MPa")
            last = p
        print(f"{engine}: " + "; ".join(line))
PY
