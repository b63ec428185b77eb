#!/usr/bin/env bash
# Sanitizer builds of certgrasp. Usage:
#
#   scripts/sanitize.sh [asan|tsan|tsan-threads|all] [extra ctest / gtest arguments]
#
#   asan (default)  g++, -fsanitize=address,undefined (-fno-sanitize-recover=all: any UBSan
#                   report fails its test), Release + -g1, in build-asan/; fetches the real test
#                   meshes into build-asan/test-data and runs the WHOLE suite with ctest.
#   tsan            g++, -fsanitize=thread, in build-tsan/; the WHOLE suite with ctest (the CLI
#                   tests run the instrumented certgrasp executable, so its threads are checked
#                   too).
#   tsan-threads    the quick subset in build-tsan/: only the tests that start threads (the
#                   concurrent qhull / exact hull / object tests, the timeout-guarded
#                   degenerate-geometry tests, which run their work in std::async, and the ICR
#                   regions grown on threads), by the test binary directly.
#   all             asan, then tsan.
#
# Benchmarks and the Python module are not built. Each phase prints its wall time; the exit code is non-zero when the
# build fails or any test fails (a sanitizer report makes its test fail). The dependencies are
# the normal ones (scripts/install-deps.sh); g++ ships both runtimes (libasan, libubsan, libtsan).
# Timings and results of the last run here: docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-asan}
shift || true
jobs=$(nproc)

phase() {  # phase NAME COMMAND...: runs and times one step
  local name=$1 start=$SECONDS rc=0
  shift
  echo "== $name"
  "$@" || rc=$?
  echo "== $name: $((SECONDS - start)) s (exit $rc)"
  return $rc
}

configure() {  # configure DIR SANITIZERS
  # No Python module: an instrumented extension cannot load into the uninstrumented python3
  # (it would need LD_PRELOAD of the sanitizer runtime); its C++ code is the library tested here.
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g1 \
    -DCERTGRASP_SANITIZE="$2" -DCERTGRASP_BUILD_BENCHMARKS=OFF -DCERTGRASP_BUILD_PYTHON=OFF >/dev/null
}

run_asan() {
  phase "asan: configure" configure build-asan address,undefined
  phase "asan: build" cmake --build build-asan --parallel "$jobs"
  phase "asan: test data" scripts/fetch_test_data.sh build-asan/test-data
  # detect_leaks: GMP/CGAL statics are freed at exit or suppressed below; a leak fails the test.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  phase "asan: ctest" ctest --test-dir build-asan --output-on-failure --parallel "$jobs" --timeout 1800 "$@"
}

build_tsan() {
  phase "tsan: configure" configure build-tsan thread
  phase "tsan: build" cmake --build build-tsan --parallel "$jobs" --target certgrasp_tests
  phase "tsan: test data" scripts/fetch_test_data.sh build-tsan/test-data
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
}

run_tsan() {
  build_tsan
  phase "tsan: ctest" ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" --timeout 3600 "$@"
}

run_tsan_threads() {
  build_tsan
  local filter='*Concurrent*:*Thread*:Degenerate*:IcrRegionGrowing.*'
  phase "tsan: threaded tests" build-tsan/tests/certgrasp_tests --gtest_filter="$filter" "$@"
}

case "$mode" in
  asan) run_asan "$@" ;;
  tsan) run_tsan "$@" ;;
  tsan-threads) run_tsan_threads "$@" ;;
  all) run_asan "$@" && run_tsan "$@" ;;
  *) echo "usage: $0 [asan|tsan|tsan-threads|all] [extra test arguments]" >&2; exit 1 ;;
esac
