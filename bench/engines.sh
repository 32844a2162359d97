#!/usr/bin/env bash
# Engine and time-step independence of the fracture (issue 19): the default body (0.5 m glass
# spot, 10k tets, first fracture only) dropped in Bullet and in ODE, with the force shared among
# the contacts by the body's stiffness (the default) and as the engine split it (--contact-share
# engine), 3 seeds per point:
#   heights 3-10 m (8 points) at 60 Hz, and heights 5 and 8 m at 60, 120 and 240 Hz.
# Writes bench/results/engines_{height,dt}_{stiffness,engine}.csv and the summary
# bench/results/engines.txt: per share rule, over the drops that broke in both engines, the median
# ODE/Bullet ratio of E_S and of the piece count (paired by height and seed), and how often the
# two engines agree on breaking; per engine and rule, the spread of the median pieces over the
# three steps (max/min - 1). About 2 minutes on 2 shared cores.
#   bash bench/engines.sh [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:-$(dirname "$here")/build}
results="$here/results"
mkdir -p "$results"
drop="$build/examples/drop_benchmark"
common=(--engine both --max-depth 1 --repeat 3 --jobs 2)
for share in stiffness engine; do
  "$drop" --sweep height --from 3 --to 10 --steps 8 --seconds 2 --contact-share "$share" "${common[@]}" \
    --csv "$results/engines_height_$share.csv" > /dev/null
  rm -f "$results/engines_dt_$share.csv"
  for dt in 0.0166666667 0.0083333333 0.0041666667; do
    "$drop" --sweep height --from 5 --to 8 --steps 2 --seconds 1.8 --dt "$dt" --contact-share "$share" "${common[@]}" \
      --csv "$results/engines_dt_$share.part.csv" > /dev/null
    if [ -f "$results/engines_dt_$share.csv" ]; then tail -n +2 "$results/engines_dt_$share.part.csv" >> "$results/engines_dt_$share.csv"
    else mv "$results/engines_dt_$share.part.csv" "$results/engines_dt_$share.csv"; fi
    rm -f "$results/engines_dt_$share.part.csv"
  done
done
/usr/bin/python3 - "$results" <<'PY' | tee "$results/engines.txt"
import csv, os, statistics, sys
results = sys.argv[1]
print("# bash bench/engines.sh: default body (0.5 m glass spot, 10k tets), first fracture, 3 seeds per point")
for share in ("stiffness", "engine"):
    rows = list(csv.DictReader(open(os.path.join(results, f"engines_height_{share}.csv"))))
    by = {}
    for r in rows:
        by.setdefault((r["height"], r["seed"]), {})[r["engine"]] = r
    energy, pieces, agree, both = [], [], 0, 0
    for pair in by.values():
        if "bullet" not in pair or "ode" not in pair:
            continue
        b, o = pair["bullet"], pair["ode"]
        agree += (b["fractured"] == o["fractured"])
        if b["fractured"] == "1" and o["fractured"] == "1":
            both += 1
            energy.append(float(o["strain_energy"]) / float(b["strain_energy"]))
            pieces.append(float(o["pieces"]) / float(b["pieces"]))
    print(f"{share:9s} heights 3-10 m: {len(by)} paired drops, engines agree on breaking in {agree}; both broke in {both}: "
          f"ODE/Bullet median E_S ratio {statistics.median(energy):.3f} (range {min(energy):.2f}-{max(energy):.2f}), "
          f"median piece ratio {statistics.median(pieces):.3f} (range {min(pieces):.2f}-{max(pieces):.2f})")
    rows = list(csv.DictReader(open(os.path.join(results, f"engines_dt_{share}.csv"))))
    for engine in ("bullet", "ode"):
        for height in sorted({r["height"] for r in rows}, key=float):
            med = {}
            for r in rows:
                if r["engine"] == engine and r["height"] == height:
                    med.setdefault(round(1 / float(r["dt"])), []).append(float(r["pieces"]))
            m = {hz: statistics.median(v) for hz, v in sorted(med.items())}
            spread = max(m.values()) / max(min(m.values()), 1) - 1
            print(f"{share:9s} {engine:6s} {float(height):4.1f} m: median pieces " + ", ".join(f"{hz} Hz {v:.0f}" for hz, v in m.items())
                  + f"; spread {100 * spread:.0f}%")
PY
