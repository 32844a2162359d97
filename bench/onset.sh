#!/usr/bin/env bash
# The onset of fracture at the default settings (0.5 m glass spot, 10k tets, default budgets, first
# fracture only), both engines, 3 seeds per point, for both crack-energy rules (total: all of E_S
# pays for cracks; above-strength: only what exceeds sigma_t^2 / 2E, the default):
#   heights 0.25-10 m (40 points) and Gc 2-2000 J/m^2 (10 log-spaced points) at 6 m.
# Writes bench/results/onset_{height,toughness}_{total,above-strength}.csv and the summary
# bench/results/onset.txt (lowest breaking height and its median pieces; Spearman rho of the
# median pieces against height and Gc). Chart: plot_onset.py. About 10 minutes on 2 shared cores.
#   bash bench/onset.sh [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-$(dirname "$here")/build}
results="$here/results"
mkdir -p "$results"
drop="$build/examples/drop_benchmark"
common=(--engine both --max-depth 1 --seconds 2 --repeat 3 --jobs 2)
for rule in total above-strength; do
  "$drop" --sweep height --from 0.25 --to 10 --steps 40 --crack-energy "$rule" "${common[@]}" \
    --csv "$results/onset_height_$rule.csv" > /dev/null
  "$drop" --sweep toughness --from 2 --to 2000 --steps 10 --height 6 --crack-energy "$rule" "${common[@]}" \
    --csv "$results/onset_toughness_$rule.csv" > /dev/null
done
/usr/bin/python3 - "$results" <<'PY' | tee "$results/onset.txt"
import csv, os, statistics, sys
results = sys.argv[1]

def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):  # ties share their mean rank
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return r

def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    mx, my = statistics.mean(rx), statistics.mean(ry)
    num = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    den = (sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry)) ** 0.5
    return num / den if den > 0 else float("nan")

print("# bench/onset.sh: drop_benchmark --sweep ... --engine both --max-depth 1 --seconds 2 --repeat 3 (default scene otherwise)")
for rule in ("total", "above-strength"):
    for sweep, key in (("height", "height"), ("toughness", "Gc")):
        rows = list(csv.DictReader(open(os.path.join(results, f"onset_{sweep}_{rule}.csv"))))
        for engine in ("bullet", "ode"):
            mine = [r for r in rows if r["engine"] == engine and not r["error"]]
            xs = sorted({float(r[key]) for r in mine})
            med = [statistics.median(int(r["pieces"]) for r in mine if float(r[key]) == x) for x in xs]
            line = f"{rule} {sweep} {engine}: "
            if sweep == "height":
                broke = [(x, m) for x, m in zip(xs, med) if m > 1]
                if broke:
                    x0 = broke[0][0]
                    tail = [(x, m) for x, m in zip(xs, med) if x >= x0]
                    rho = spearman([x for x, _ in tail], [m for _, m in tail])
                    line += f"lowest breaking height {x0:.3g} m, median pieces there {broke[0][1]:g}; rho(pieces, height >= it) {rho:.3f}; "
            else:
                line += f"rho(pieces, Gc) {spearman(xs, med):.3f}; "
            line += "medians " + " ".join(f"{x:.3g}:{m:g}" for x, m in zip(xs, med))
            print(line)
PY
