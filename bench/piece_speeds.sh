#!/usr/bin/env bash
# Piece speeds of the default drop, both engines, both ways of sharing E_S - E_F (one tau for all,
# or each piece held to the energy released in it): drop_benchmark --no-pace, SEEDS seeds each.
# Writes every run's JSON line and the medians to bench/results/piece_speeds.txt and every piece's
# mass and speed (seed 1) to bench/results/piece_speeds.csv (chart: plot_speeds.py).
#   bash bench/piece_speeds.sh [SEEDS=5] [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
seeds=${1:-5}
build=${2:-$(dirname "$here")/build}
out="$here/results/piece_speeds.txt"
csv="$here/results/piece_speeds.csv"
mkdir -p "$here/results"
lines=$(mktemp)
pieces=$(mktemp)
trap 'rm -f "$lines" "$pieces"' EXIT
echo "engine,speeds,event,mass_kg,speed_m_s,speed_change_m_s" > "$csv"
for ((seed = 1; seed <= seeds; ++seed)); do
  for engine in bullet ode; do
    for speeds in global local; do
      "$build/examples/drop_benchmark" --engine "$engine" --no-pace --seed "$seed" --piece-speeds "$speeds" \
        --piece-speeds-csv "$pieces" | tail -n 1 | sed "s/^{/{\"speeds\": \"$speeds\", /" >> "$lines"
      if [[ $seed == 1 ]]; then tail -n +2 "$pieces" >> "$csv"; fi
    done
  done
done
{
  echo "# drop_benchmark --engine E --no-pace --seed S --piece-speeds R (default scene: 0.5 m glass spot, 4 m), seeds 1-$seeds"
  echo "# $(date -u +%Y-%m-%d), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), Release"
  cat "$lines"
  /usr/bin/python3 - "$lines" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("# medians (min - max) per engine and rule; ratio = fastest piece / the impact's speed change")
for engine in ("bullet", "ode"):
    for speeds in ("global", "local"):
        mine = [r for r in rows if r["engine"] == engine and r["speeds"] == speeds]
        ratio = [r["max_piece_speed"] / r["speed_change"] for r in mine]
        fast = [r["max_piece_speed"] for r in mine]
        diss = [r["dissipated_energy"] for r in mine]
        count = [r["pieces"] for r in mine]
        print(f"{engine} {speeds}: max_piece_speed {statistics.median(fast):.3g} m/s ({min(fast):.3g} - {max(fast):.3g}), "
              f"ratio {statistics.median(ratio):.3g} ({min(ratio):.3g} - {max(ratio):.3g}), "
              f"dissipated_energy {statistics.median(diss):.3g} J, pieces {statistics.median(count):.0f}")
PY
} > "$out"
cat "$out"
