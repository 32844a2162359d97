#!/usr/bin/env bash
# Regenerates every chart in bench/charts from the result CSVs in bench/results:
#   plot_drops.py     pieces against height / toughness, fracture time against pieces (drop_*.csv)
#   plot_accuracy.py  speed against accuracy, energy against resolution, pieces against resolution (accuracy*.csv)
#   plot_fracture.py  fracture time per phase against pieces, naive-loop and voro++ ratios (fracture_event.csv)
#   plot_failures.py  where naive methods fail (failure_*.csv), when that script is present
#   plot_rain.py      frame cost against live debris, per debris policy (rain_steps.csv)
#   plot_speeds.py    the default drop's piece speeds, one tau against local energy (piece_speeds.csv)
#   plot_onset.py     pieces against height and Gc at the default settings, per crack-energy rule (onset_*.csv)
#   plot_engines.py   Bullet against ODE per drop, per contact-share rule (engines_height_*.csv)
#   plot_length.py    the strength's tension and the pieces against tets, with and without a material length (length.csv)
#
#   bash bench/plot_all.sh                      # charts only, from the CSVs already in bench/results
#   bash bench/plot_all.sh --rerun              # re-run the benchmarks first (Release build in ./build)
#   bash bench/plot_all.sh --rerun --build DIR  # ... with the benchmarks of another build directory
#   --results DIR, --charts DIR                 # read / write elsewhere than bench/results, bench/charts
#
# --rerun configures and builds the benchmark targets (-DFRACTURE_BUILD_BENCH=ON) and runs, each
# writing its CSV (and table) into bench/results:
#   OPENBLAS_NUM_THREADS=1 bench_accuracy --hertz --prefix bench/results/accuracy   (~12 min on 2 shared cores)
#   bench_fracture --runs 5 --csv bench/results/fracture_event.csv  (a few minutes: the naive loop)
#   bench_failures --out bench/results                              (when built)
#   bench_rain --engine both --repeat 3 --csv bench/results/rain.csv --steps-csv bench/results/rain_steps.csv (~4 min, paced)
#   bash bench/frame_budget.sh 5                                     (the default drop's frame figures, ~1 min)
#   bash bench/piece_speeds.sh 5                                     (the default drop's piece speeds, ~1 min)
#   bash bench/onset.sh                                              (the onset of fracture at the defaults, ~10 min)
#   bash bench/engines.sh                                            (engine and time-step independence, ~2 min)
#   bash bench/resolution.sh                                         (mesh independence, ~3 min)
#   bash bench/length.sh                                             (the material length against resolution, ~2 min)
#   drop_benchmark --sweep height 1-10 m (Gc 300 J/m^2), --sweep toughness 8-2000 J/m^2 at 5, 8, 12 m,
#     3 seeds each, both engines, first fracture only (73 s on 2 shared cores, 2026-12-18)
# The charts need matplotlib for /usr/bin/python3 (Debian: python3-matplotlib).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
results="$here/results"
charts="$here/charts"
build="$root/build"
rerun=0
python=/usr/bin/python3

while [[ $# -gt 0 ]]; do
  case "$1" in
    --rerun) rerun=1 ;;
    --build) build=$(realpath -m "$2"); shift ;;
    --results) results=$(realpath -m "$2"); shift ;;
    --charts) charts=$(realpath -m "$2"); shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) echo "plot_all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if ! "$python" -c 'import matplotlib' 2>/dev/null; then
  echo "plot_all.sh: $python has no matplotlib (Debian: sudo apt-get install python3-matplotlib)" >&2
  exit 1
fi
mkdir -p "$results" "$charts"

if [[ $rerun == 1 ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFRACTURE_BUILD_BENCH=ON >/dev/null
  targets=(bench_accuracy bench_fracture bench_rain drop_benchmark)
  grep -q 'bench_failures' "$root/bench/failures/CMakeLists.txt" 2>/dev/null && targets+=(bench_failures)
  for t in "${targets[@]}"; do
    cmake --build "$build" --target "$t" --parallel 2 || echo "plot_all.sh: could not build $t; its charts use the CSVs already there" >&2
  done
  bin="$build/bench"
  cd "$root"
  if [[ -x "$bin/bench_accuracy" ]]; then
    echo "== bench_accuracy"
    # One BLAS thread: every backend single-threaded (Eigen's are), and on a shared machine
    # OpenBLAS' threads made CHOLMOD's impacts 2-3x slower (bench/results/accuracy.md).
    { echo "# OPENBLAS_NUM_THREADS=1 $bin/bench_accuracy --hertz --prefix $results/accuracy"
      OPENBLAS_NUM_THREADS=1 "$bin/bench_accuracy" --hertz --prefix "$results/accuracy"; } | tee "$results/accuracy.txt"
  fi
  if [[ -x "$bin/bench_fracture" ]]; then
    echo "== bench_fracture"
    "$bin/bench_fracture" --runs 5 --csv "$results/fracture_event.csv" | tee "$results/fracture_event.txt"
  fi
  failures=$(find "$build" -name bench_failures -type f -perm -u+x 2>/dev/null | head -1)
  if [[ -n "$failures" ]]; then
    echo "== bench_failures"
    "$failures" --out "$results"
  fi
  if [[ -x "$bin/bench_rain" ]]; then
    echo "== bench_rain"
    "$bin/bench_rain" --engine both --repeat 3 --csv "$results/rain.csv" --steps-csv "$results/rain_steps.csv" | tee "$results/rain.txt"
  fi
  drop=$(find "$build" -name drop_benchmark -type f -perm -u+x 2>/dev/null | head -1)
  if [[ -n "$drop" ]]; then
    echo "== drop_benchmark sweeps (both engines, first fracture only)"
    common=(--engine both --max-depth 1 --max-pieces 1024 --tets 3000 --seconds 1.8 --repeat 3 --jobs 2)
    "$drop" --sweep height --from 1 --to 10 --steps 10 --Gc 300 "${common[@]}" \
      --csv "$results/drop_height.csv" > "$results/drop_height.txt"
    for h in 5 8 12; do
      "$drop" --sweep toughness --from 8 --to 2000 --steps 8 --height "$h" "${common[@]}" \
        --csv "$results/drop_toughness_${h}m.csv" > "$results/drop_toughness_${h}m.txt"
    done
    echo "== the default drop's frame budget"
    bash "$here/frame_budget.sh" 5 "$build"
    echo "== the default drop's piece speeds"
    bash "$here/piece_speeds.sh" 5 "$build"
    echo "== the onset of fracture at the defaults"
    bash "$here/onset.sh" "$build"
    echo "== engine and time-step independence"
    bash "$here/engines.sh" "$build"
    echo "== mesh independence"
    bash "$here/resolution.sh" "$build"
    echo "== the material length against resolution"
    bash "$here/length.sh" "$build"
  fi
fi

status=0
run() {
  echo "== $*"
  "$python" "$@" || { echo "plot_all.sh: $1 failed" >&2; status=1; }
}
run "$here/plot_drops.py" "$results" "$charts"
run "$here/plot_accuracy.py" "$results" "$charts"
run "$here/plot_fracture.py" "$results" "$charts"
if [[ -f "$results/rain_steps.csv" ]]; then run "$here/plot_rain.py" "$results" "$charts"; fi
if [[ -f "$results/piece_speeds.csv" ]]; then run "$here/plot_speeds.py" "$results" "$charts"; fi
if compgen -G "$results/onset_*.csv" >/dev/null; then run "$here/plot_onset.py" "$results" "$charts"; fi
if compgen -G "$results/engines_height_*.csv" >/dev/null; then run "$here/plot_engines.py" "$results" "$charts"; fi
if [[ -f "$results/length.csv" ]]; then run "$here/plot_length.py" "$results" "$charts"; fi
if [[ -f "$here/plot_failures.py" ]]; then
  if compgen -G "$results/failure_*.csv" >/dev/null; then
    run "$here/plot_failures.py" --results "$results" --charts "$charts"
  else
    echo "== plot_failures.py skipped: no $results/failure_*.csv yet (build/bench/bench_failures --out bench/results)"
  fi
fi
echo "charts in $charts:"
ls -1 "$charts"/*.png
exit $status
