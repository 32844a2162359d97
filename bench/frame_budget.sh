#!/usr/bin/env bash
# The frame budget of the default drop, both engines: drop_benchmark (no arguments but --engine,
# paced at 60 Hz as a game steps) run RUNS times per engine, the engines taking turns; writes every
# run's JSON line and the medians of the frame fields to bench/results/frame_budget.txt.
#   bash bench/frame_budget.sh [RUNS=5] [BUILD=build]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
runs=${1:-5}
build=${2:-$(dirname "$here")/build}
out="$here/results/frame_budget.txt"
mkdir -p "$here/results"
lines=$(mktemp)
for ((k = 1; k <= runs; ++k)); do
  for engine in bullet ode; do
    "$build/examples/drop_benchmark" --engine "$engine" | tail -n 1 >> "$lines"
  done
done
{
  echo "# drop_benchmark --engine E (default scene: 0.5 m glass spot, 10k tets, 4 m, 60 Hz, paced), $runs runs per engine"
  echo "# $(date -u +%Y-%m-%d), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) hardware threads, Release"
  cat "$lines"
  /usr/bin/python3 - "$lines" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
fields = ["max_update_ms", "p99_step_ms", "max_step_ms", "insert_latency_steps", "world_us_per_piece", "fracture_ms", "pieces", "events"]
print("# medians (min - max) per engine")
for engine in ("bullet", "ode"):
    mine = [r for r in rows if r["engine"] == engine]
    cells = []
    for f in fields:
        v = [r[f] for r in mine]
        cells.append(f"{f} {statistics.median(v):.4g} ({min(v):.4g} - {max(v):.4g})")
    hashes = sorted({r["hash"] for r in mine})
    print(f"{engine}: " + ", ".join(cells) + f"; hashes {' '.join(hashes)}")
PY
} > "$out"
rm -f "$lines"
cat "$out"
