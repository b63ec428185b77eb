#!/usr/bin/env bash
# Soak runs of certgrasp (the driver is scripts/soak.py; figures of the last run: docs/robustness.md,
# section "Soak runs"). Usage:
#
#   scripts/soak.sh [cli|python|both] [--duration S] [--build DIR] [other scripts/soak.py options]
#
#   cli       thousands of `certgrasp quality | icr | grasp` child processes on real meshes: good
#             runs, bad inputs, fuzzed meshes, runs cancelled by SIGINT / SIGTERM (exit codes,
#             whole-or-absent outputs, no temporaries left, peak RSS per command flat)
#   python    one long-lived Python process calling the module (typed errors, answers stable,
#             Ctrl-C during long calls, VmRSS flat after the warm-up)
#   both      (default) cli, then python; each for --duration seconds (default 300)
#
# --build defaults to build/. The real test meshes are fetched into BUILD/test-data first. A
# sanitizer build (CERTGRASP_SANITIZE in its CMakeCache.txt, e.g. build-asan/ of
# scripts/sanitize.sh) gets the ASan options of scripts/sanitize.sh with LeakSanitizer on, so
# every child that exits normally is checked for leaks, and any sanitizer report fails the run;
# its Python module is not built, so only the cli mode runs there.
# Memcheck instead of a sanitizer build (no rebuild; slow, so small meshes):
#   scripts/soak.sh cli --meshes cube,box --startup-grace 60 --cancel-max-delay 30 \
#     --wrap 'valgrind -q --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=99'
# Exit status: that of scripts/soak.py (0: every check held).
set -euo pipefail
cd "$(dirname "$0")/.."

mode=both
case "${1:-}" in cli | python | both) mode=$1; shift ;; esac
build=build
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    --build) build=${args[i + 1]} ;;
    --build=*) build=${args[i]#--build=} ;;
  esac
done

scripts/fetch_test_data.sh "$build/test-data"
if grep -Eq '^CERTGRASP_SANITIZE:[A-Z]+=.+' "$build/CMakeCache.txt" 2>/dev/null; then
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
fi
# Debian's interpreter: the one that has numpy and that the module is built for.
exec /usr/bin/python3 scripts/soak.py --mode "$mode" --build "$build" "${args[@]}"
