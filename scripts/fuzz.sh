#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ into build-fuzz (Clang, -fsanitize=fuzzer,address,undefined)
# and runs each for SECONDS_PER_TARGET seconds (default 60), starting from the seeds in
# fuzz/corpus/<name> (read only; new inputs go to build-fuzz/corpus/<name>). Stops at the first
# target that finds a crash, a leak, undefined behaviour or a broken invariant; the input that
# did it is in build-fuzz/artifacts/. Prints the executions of every target.
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]        FUZZ_TARGETS="fuzz_obj fuzz_vtk" to run a subset
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
targets="${FUZZ_TARGETS:-fuzz_obj fuzz_vtk fuzz_gmsh fuzz_tetgen fuzz_read_tet_mesh fuzz_pieces}"
jobs="${FUZZ_BUILD_JOBS:-$(nproc)}"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 1; }

# Only the core is needed: no optional backend, no tests.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DFRACTURE_BUILD_FUZZERS=ON -DFRACTURE_BUILD_TESTS=OFF -DFRACTURE_BUILD_EXAMPLES=OFF -DFRACTURE_BUILD_BENCH=OFF \
  -DFRACTURE_INSTALL=OFF -DFRACTURE_COMPILED=OFF -DFRACTURE_WITH_CHOLMOD=OFF -DFRACTURE_WITH_OPENVDB=OFF -DFRACTURE_WITH_BULLET=OFF \
  -DFRACTURE_WITH_ODE=OFF -DFRACTURE_REQUIRE_ALL_BACKENDS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build build-fuzz --parallel "$jobs" --target $targets

mkdir -p build-fuzz/artifacts
summary=""
for target in $targets; do
  name="${target#fuzz_}"
  work="build-fuzz/corpus/$name"
  mkdir -p "$work"
  log="build-fuzz/$target.log"
  max_len=4096
  [ "$name" = pieces ] && max_len=1024
  echo "== $target: ${seconds} s"
  status=0
  # -rss_limit_mb: the readers refuse counts the file cannot hold before allocating, so a large
  # allocation is a finding. Leaks are checked (-detect_leaks=1 is libFuzzer's default with ASan).
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "build-fuzz/fuzz/$target" "$work" "fuzz/corpus/$name" -max_total_time="$seconds" -max_len="$max_len" \
    -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$target-" \
    >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log"
    echo "fuzz.sh: $target FAILED after $execs executions (log: $log, input: build-fuzz/artifacts/$target-*)" >&2
    exit 1
  fi
  summary+="$(printf '%-20s %12s executions, no finding' "$target" "$execs")"$'\n'
  echo "   $execs executions, no finding"
done
echo
echo "fuzz summary (${seconds} s per target):"
printf '%s' "$summary"
