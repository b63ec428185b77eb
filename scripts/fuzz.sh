#!/usr/bin/env bash
# libFuzzer runs of certgrasp's parsers. Usage:
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#
# Targets (fuzz/targets.hpp): wrench_file mesh_off mesh_obj mesh_ply mesh_stl cloud_xyz
# cloud_ply rational; default all, 60 s each. Examples:
#   scripts/fuzz.sh                     # a 1-minute run of every target (~8 min)
#   scripts/fuzz.sh 3600 mesh_ply       # an hour on the PLY reader
#   FUZZ_JOBS=2 scripts/fuzz.sh 600     # two parallel libFuzzer processes per target
#
# What it does:
#  1. installs clang-14 and libclang-rt-14-dev (libFuzzer's runtime, libclang_rt.fuzzer) when
#     missing, with apt-get (root). These are NOT part of scripts/install-deps.sh: the normal
#     build and CI use g++ only.
#  2. configures build-fuzz/ with clang++-14, -DCERTGRASP_FUZZ=ON and
#     -DCERTGRASP_SANITIZE=address,undefined (tests and benchmarks off) and builds
#     build-fuzz/fuzz/fuzz_<target>.
#  3. runs each target on a working corpus build-fuzz/corpus/<target> (seeded from
#     fuzz/corpus/<target> and fuzz/corpus/regressions/<target>; it grows, keep it between runs)
#     for SECONDS_PER_TARGET with -timeout=20 (a hang) and -rss_limit_mb=2048 (a memory blow-up),
#     and the dictionary fuzz/dict/<format>.dict when present. Findings are written to
#     build-fuzz/artifacts/<target>/crash-*, timeout-*, oom-*, leak-*.
#  4. prints the findings and exits 1 if there are any.
#
# A finding: reproduce with `build-fuzz/fuzz/fuzz_<target> FILE`, minimise with
# `build-fuzz/fuzz/fuzz_<target> -minimize_crash=1 -runs=10000 FILE`, then copy it into
# fuzz/corpus/regressions/<target>/ (tests/robustness/fuzz_smoke_test.cpp replays that
# directory in the default suite) and add a named test to tests/robustness/fuzz_regression_test.cpp.
# Without clang, the same target bodies run deterministically (g++) with
#   CERTGRASP_FUZZ_SMOKE_SCALE=50 build/tests/certgrasp_tests --gtest_filter='FuzzSmoke.*'
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
jobs=${FUZZ_JOBS:-1}

if ! command -v clang++-14 >/dev/null 2>&1 ||
   ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi

start=$SECONDS
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS=-g1 -DCERTGRASP_FUZZ=ON -DCERTGRASP_SANITIZE=address,undefined \
  -DCERTGRASP_BUILD_TESTS=OFF -DCERTGRASP_BUILD_BENCHMARKS=OFF >/dev/null
read -r -a all_targets < <(tr ';' ' ' < build-fuzz/fuzz/targets.txt)
targets=("$@")
((${#targets[@]})) || targets=("${all_targets[@]}")
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"
echo "== build: $((SECONDS - start)) s"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
found=0
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t
  artifacts=build-fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  cp -n fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  cp -n fuzz/corpus/regressions/"$t"/* "$corpus"/ 2>/dev/null || true
  dict=()
  case $t in
    mesh_*|cloud_*) [ -f "fuzz/dict/${t#*_}.dict" ] && dict=(-dict="fuzz/dict/${t#*_}.dict") ;;
    *) [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict") ;;
  esac
  echo "== fuzz_$t: ${seconds} s"
  parallel=()
  ((jobs > 1)) && parallel=(-jobs="$jobs" -workers="$jobs")  # logs then in ./fuzz-N.log
  rc=0
  build-fuzz/fuzz/fuzz_"$t" "$corpus" "${dict[@]}" "${parallel[@]}" -max_total_time="$seconds" \
    -timeout=20 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts"/ 2>"build-fuzz/fuzz_$t.log" || rc=$?
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+.*DONE" "build-fuzz/fuzz_$t.log" || true
  if ((rc != 0)) || compgen -G "$artifacts/*" >/dev/null; then
    found=1
    echo "   FINDINGS (log: build-fuzz/fuzz_$t.log):"
    ls -1 "$artifacts"
  fi
done
((found == 0)) && echo "no findings" || echo "findings: see build-fuzz/artifacts/"
exit $found
