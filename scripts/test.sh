#!/usr/bin/env bash
# Every test: set up, build, run the whole CTest suite (unit, physics, install test) in Release;
# then the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan); then
# each libFuzzer target of fuzz/ briefly (scripts/fuzz.sh, build-fuzz). Prints each stage's time.
#   FRACTURE_TEST_SANITIZE=0 / FRACTURE_TEST_FUZZ=0 skip the second and third parts.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
stamp() { date +%s; }
t0=$(stamp)

# 1. Release.
bash scripts/build.sh
(cd build && ctest --output-on-failure --parallel "$jobs" --timeout 1200)
t1=$(stamp)
echo "test.sh: Release build + suite: $((t1 - t0)) s"

# 2. The same suite under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan), every test
# but install_consumer: it builds a consumer project against the installed package with the
# consumer's own unsanitized flags, which cannot link the sanitized libraries (the Release run
# above covers it); the conformance suite's second, synchronous run (workers off): the
# sanitizers watch the threaded default run, the Release run covers both; and the two extra
# pins of the reference drop (the thesis' rules, two BLAS threads), the same code as the pinned
# drop the sanitizers do run. GCC, as in Release:
# the same floating-point results, so the pinned hash and the chaotic drops are the same scenes
# (Clang compiles this code 1.5x faster under the sanitizers but gives other pieces). -O1 keeps
# the run fast enough; NDEBUG as in Release.
# Any UB aborts (-fno-sanitize-recover=undefined); leaks fail the test that made them
# (LeakSanitizer, on by default with ASan on x86_64 Linux).
if [ "${FRACTURE_TEST_SANITIZE:-1}" != 0 ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DFRACTURE_SANITIZE=ON -DFRACTURE_REQUIRE_ALL_BACKENDS=ON \
    -DFRACTURE_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan --parallel "$jobs"
  t_built=$(stamp)
  echo "test.sh: sanitizer build: $((t_built - t1)) s"
  export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan.supp:print_suppressions=0"
  (cd build-asan && ctest --output-on-failure --parallel "$jobs" --timeout 3000 \
    -E '^install_consumer$|^fracture_tests_conformance_synchronous:|^drop:reference_hash_(thesis_rules|blas_threads)$')
  t2=$(stamp)
  echo "test.sh: sanitizer suite: $((t2 - t_built)) s"
fi

# 3. Fuzzing: each target about 10 s from its seed corpus (about a minute in all).
if [ "${FRACTURE_TEST_FUZZ:-1}" != 0 ]; then
  t2=$(stamp)
  bash scripts/fuzz.sh "${FRACTURE_TEST_FUZZ_SECONDS:-10}"
  echo "test.sh: fuzz build + runs: $(($(stamp) - t2)) s"
fi
echo "test.sh: all passed in $(($(stamp) - t0)) s"
