#!/usr/bin/env bash
# Mutation check of the certified path: applies deliberate bugs one at a time to a copy of the
# sources and requires the test suite to FAIL ("kill" the mutant) for each. Usage:
#
#   scripts/mutants.sh                     every mutant. Time: the set-up is a full build (6-8 min
#                                          on an idle 2-core machine, 25 min under load) and the
#                                          unmutated suite (5-13 min); then a killed mutant takes
#                                          well under a minute, a survivor a whole suite run
#   scripts/mutants.sh --only A,B          a subset
#   scripts/mutants.sh --list              the mutants (name, file, description); nothing built
#   scripts/mutants.sh --check             only whether every mutant still applies (STALE check)
#   scripts/mutants.sh --full              ignore the per-mutant test filters (see below)
#   scripts/mutants.sh --keep              keep the work directory (printed) for inspection
#   scripts/mutants.sh --reuse DIR         reuse a work directory kept by --keep: its source copy
#                                          (any mutant left applied is reverted first) and build
#
# The mutants (file, exact old text, new text, description) are in scripts/mutants.py. Nothing
# in this repository is modified: the sources are copied into a temporary directory under
# ${TMPDIR:-/tmp} (removed on exit) and built there, once, in Release with Ninja (targets
# certgrasp_cli and certgrasp_tests). Test meshes: scripts/fetch_test_data.sh, or a copy of the
# directory $TEST_DATA when set (e.g. TEST_DATA=build/test-data). The unmutated suite must pass
# first (else exit 2, listing its failing tests). Then, for each mutant:
#   - its old text must occur exactly once in its file, else STALE (the list must be updated);
#   - the file is mutated, the two targets rebuilt incrementally; a failed build is
#     "KILLED (build)" (mutants are written to compile, so it means the list needs a look);
#   - the test binary runs with --gtest_fail_fast, first with the mutant's filter (the fast
#     suites of the mutated code, to find a killing test quickly), then, if that passes, with
#     every other test: a mutant is SURVIVED only when the whole suite passes (--full: the whole
#     suite in one run). A test run that fails or crashes is KILLED (the failing test is
#     reported); one whose test runs far longer than in the unmutated run (5x + 30 s, at least
#     60 s) or whose run exceeds MUTANTS_TIMEOUT is stopped and "KILLED (timeout)";
#   - the original file is written back (byte for byte, checked).
# At the end a table (mutant, result, seconds, failing test) is printed, and also written to the
# file $MUTANTS_OUT when that is set. Exit status: 0 when every mutant is KILLED, 1 when any is
# SURVIVED or STALE, 2 when the set-up (copy, configure, build, unmutated suite) fails.
#
# Environment: MUTANTS_SOURCE=worktree (default: the working tree's tracked files plus untracked,
# not ignored ones, e.g. new tests not yet added) or head (`git archive HEAD`); MUTANTS_JOBS
# (build parallelism, default 2); MUTANTS_TIMEOUT (seconds per test run, default 4x the unmutated
# suite, at least 900); MUTANTS_OUT; MUTANTS_LOG_DIR (keep every build and test log there);
# TEST_DATA; MUTANTS_EXCLUDE: GoogleTest patterns (A.b:C.*) left out of EVERY run, for a test
# that is red in the unmutated tree through no fault of a mutant (named in the table's header;
# use sparingly: a mutant only that test would kill then survives).
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
py=/usr/bin/python3
helper=$here/mutants.py
jobs=${MUTANTS_JOBS:-2}
source_kind=${MUTANTS_SOURCE:-worktree}
full=0 keep=0 check_only=0 list=0 reuse="" only=()

usage() { sed -n '2,/^set -uo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
die() { echo "mutants.sh: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --list) list=1 ;;
    --only) [ $# -ge 2 ] || die "--only needs NAME[,NAME...]"; only=(--only "$2"); shift ;;
    --only=*) only=(--only "${1#--only=}") ;;
    --full) full=1 ;;
    --keep) keep=1 ;;
    --reuse) [ $# -ge 2 ] || die "--reuse needs a directory"; reuse=$2; shift ;;
    --check) check_only=1 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
  shift
done
if [ "$list" = 1 ]; then exec "$py" "$helper" list "${only[@]}"; fi
names=$("$py" "$helper" names "${only[@]}") || exit 2
[ -n "$names" ] || die "no mutants selected"
total=$(echo "$names" | wc -l)

start_all=$SECONDS
if [ -n "$reuse" ]; then
  [ -d "$reuse/src" ] && [ -f "$reuse/revision" ] || die "$reuse is not a work directory kept by --keep"
  work=$(cd "$reuse" && pwd)
  keep=1
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/certgrasp-mutants.XXXXXX") || die "cannot create a work directory"
fi
cleanup() {
  if [ "$keep" = 1 ]; then echo "mutants.sh: work directory kept: $work (--reuse $work)"; else rm -rf "$work"; fi
}
trap cleanup EXIT
trap 'echo "mutants.sh: interrupted" >&2; exit 130' INT TERM
src=$work/src build=$work/build backup=$work/backup logs=$work/logs results=$work/results.tsv
mkdir -p "$src" "$backup" "$logs"
: >"$results"
# The list this run was started with (scripts/mutants.py may be edited while it runs).
cp "$helper" "$work/mutants.py" || die "cannot copy $helper"
helper=$work/mutants.py

elapsed() { echo "$((SECONDS - $1))"; }
keep_log() { [ -n "${MUTANTS_LOG_DIR:-}" ] && mkdir -p "$MUTANTS_LOG_DIR" && cp "$1" "$MUTANTS_LOG_DIR/"; true; }

# ---- 1. the source copy ---------------------------------------------------------------------
if [ -n "$reuse" ]; then
  # A run interrupted between apply and revert left its original in backup/: put it back.
  for orig in "$backup"/*.orig; do
    [ -e "$orig" ] || continue
    n=$(basename "$orig" .orig)
    "$py" "$helper" revert "$src" "$n" "$backup" || die "cannot revert the leftover mutant $n"
    echo "== reverted the leftover mutant $n"
  done
  source_kind=reuse
  revision="$(cat "$work/revision") (reused)"
fi
case "$source_kind" in
  reuse) ;;
  head)
    git -C "$repo" archive HEAD | tar -x -C "$src" || die "git archive HEAD failed"
    revision="HEAD $(git -C "$repo" rev-parse --short HEAD)"
    ;;
  worktree)
    # Tracked files (index) plus untracked, not ignored ones, as they are in the working tree now;
    # files deleted from the working tree are skipped.
    (cd "$repo" && git ls-files -z --cached --others --exclude-standard | sort -zu |
      while IFS= read -r -d '' f; do
        if [ -f "$f" ] || [ -L "$f" ]; then printf '%s\0' "$f"; fi
      done | xargs -0 cp -P --parents -t "$src") || die "copying the working tree failed"
    revision="working tree of $(git -C "$repo" rev-parse --short HEAD) (tracked + untracked files, $(date '+%F %T'))"
    ;;
  *) die "MUTANTS_SOURCE must be worktree or head, not '$source_kind'" ;;
esac
[ -n "$reuse" ] || echo "$revision" >"$work/revision"
echo "== source: $revision -> $src"

# ---- 2. every mutant must still apply --------------------------------------------------------
stale=0
for n in $names; do
  if ! reason=$("$py" "$helper" check "$src" "$n"); then
    echo "   STALE $n: $reason"
    stale=$((stale + 1))
  fi
done
echo "== $total mutants selected, $stale stale"
if [ "$check_only" = 1 ]; then
  [ "$stale" = 0 ] && exit 0 || exit 1
fi

# ---- 3. configure, build, test data, the unmutated suite -------------------------------------
build_targets() {  # build_targets LOG: the incremental build of the CLI and the test binary
  cmake --build "$build" --parallel "$jobs" --target certgrasp_cli certgrasp_tests >"$1" 2>&1
}
t=$SECONDS
echo "== configure (Release, Ninja) in $build"
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCERTGRASP_BUILD_BENCHMARKS=OFF -DCERTGRASP_BUILD_PYTHON=OFF >"$logs/configure.log" 2>&1 ||
  { tail -n 30 "$logs/configure.log" >&2; die "configure failed"; }
echo "== build certgrasp_cli certgrasp_tests (-j$jobs; a fresh build takes several minutes)"
if ! build_targets "$logs/build-base.log"; then
  grep -m 20 -E 'error|FAILED' "$logs/build-base.log" >&2
  die "the unmutated build failed (log: $logs/build-base.log; --keep keeps it)"
fi
echo "== build: $(elapsed "$t") s"
tests_bin=$build/tests/certgrasp_tests
[ -x "$tests_bin" ] || die "no test binary at $tests_bin"

if [ -n "${TEST_DATA:-}" ]; then
  [ -d "$TEST_DATA" ] || die "TEST_DATA=$TEST_DATA is not a directory"
  mkdir -p "$build/test-data" && cp -R "$TEST_DATA"/. "$build/test-data/" || die "cannot copy $TEST_DATA"
  echo "== test data copied from $TEST_DATA"
else
  "$src/scripts/fetch_test_data.sh" "$build/test-data" || die "scripts/fetch_test_data.sh failed"
  echo "== test data fetched into $build/test-data"
fi

limit=${MUTANTS_TIMEOUT:-0}
exclude=${MUTANTS_EXCLUDE:-}
base_log=-
run_tests() {  # run_tests FILTER LOG [ARGS]: the test binary (MUTANTS_EXCLUDE left out); its exit status
  # (124 when the watchdog of mutants.py run stopped a test far slower than in the unmutated run)
  local lim=$limit filter=$1 log=$2
  shift 2
  [ "$lim" -gt 0 ] || lim=7200
  if [ -n "$exclude" ]; then
    case "$filter" in *-*) filter="$filter:$exclude" ;; *) filter="$filter-$exclude" ;; esac
  fi
  (cd "$build/tests" && "$py" "$helper" run "$log" "$base_log" "$lim" -- "$tests_bin" --gtest_color=no \
    --gtest_filter="$filter" "$@")
}

t=$SECONDS
echo "== the unmutated suite (whole${exclude:+, without $exclude})"
if ! run_tests '*' "$logs/tests-base.log"; then
  keep_log "$logs/tests-base.log"
  die "the unmutated suite fails: $("$py" "$helper" failure "$logs/tests-base.log" --all) (log: $logs/tests-base.log; MUTANTS_EXCLUDE=A.b:C.d leaves tests out; --reuse DIR after --keep skips the full build)"
fi
base_seconds=$(elapsed "$t")
base_log=$logs/tests-base.log
if [ "$limit" -le 0 ]; then
  limit=$((4 * base_seconds))
  [ "$limit" -ge 900 ] || limit=900
fi
echo "== unmutated suite green: $(grep -m1 -E '^\[==========\] [0-9]+ tests' "$logs/tests-base.log" | sed 's/^\[==========\] //'), ${base_seconds} s (limit per run: ${limit} s)"

# ---- 4. the mutants --------------------------------------------------------------------------
i=0
for n in $names; do
  i=$((i + 1))
  t=$SECONDS
  tag="[$i/$total] $n"
  echo "== $tag: $("$py" "$helper" describe "$n")"
  if ! reason=$("$py" "$helper" apply "$src" "$n" "$backup"); then
    printf '%s\tSTALE\t%s\t%s\n' "$n" "$reason" 0 >>"$results"
    echo "   $tag: STALE ($reason)"
    continue
  fi
  result="" detail=""
  blog=$logs/build-$n.log
  echo "   build..."
  if ! build_targets "$blog"; then
    result="KILLED (build)"
    detail=$(grep -m1 -E 'error' "$blog" | sed "s|$src/||g" | cut -c1-200)
    keep_log "$blog"
  else
    echo "   build: $(elapsed "$t") s"
    filter=$("$py" "$helper" filter "$n")
    phases=()
    if [ "$full" = 0 ] && [ "$filter" != '*' ]; then
      phases+=("$filter" "*-$filter")  # the filter, then every other test
    else
      phases+=('*')
    fi
    for f in "${phases[@]}"; do
      tlog=$logs/tests-$n.log
      tt=$SECONDS
      case "$f" in
        '*') echo "   tests: whole suite..." ;;
        '*-'*) echo "   tests: every other test..." ;;
        *) echo "   tests: $f ..." ;;
      esac
      run_tests "$f" "$tlog" --gtest_fail_fast
      rc=$?
      keep_log "$tlog"
      if [ "$rc" = 0 ]; then
        echo "   passed (${f:0:40}) in $(elapsed "$tt") s"
        continue
      fi
      failure=$("$py" "$helper" failure "$tlog")
      if [ "$rc" = 124 ]; then
        result="KILLED (timeout)" detail=$failure
      elif [ "$rc" -gt 128 ]; then
        result="KILLED (crash)" detail="signal $((rc - 128)): $failure"
      else
        result="KILLED" detail=$failure
      fi
      # Killed only outside the filter: the filter could name that suite.
      case "$f" in '*-'*) detail="$detail (outside the mutant's filter)" ;; esac
      break
    done
    if [ -z "$result" ]; then result="SURVIVED" detail="the whole suite passes"; fi
  fi
  "$py" "$helper" revert "$src" "$n" "$backup" || die "could not revert $n: the work directory is unusable"
  secs=$(elapsed "$t")
  printf '%s\t%s\t%s\t%s\n' "$n" "$result" "$detail" "$secs" >>"$results"
  echo "   $tag: $result: $detail ($secs s)"
done

# ---- 5. the table ----------------------------------------------------------------------------
table=$(
  echo "certgrasp mutation check, $(date '+%F %T'); source: $revision"
  echo "unmutated suite: ${base_seconds} s; total runtime $(elapsed "$start_all") s${exclude:+; excluded from every run: $exclude}"
  echo
  "$py" "$helper" table "$results"
)
echo
echo "$table"
if [ -n "${MUTANTS_OUT:-}" ]; then
  echo "$table" >"$MUTANTS_OUT" || echo "mutants.sh: cannot write $MUTANTS_OUT" >&2
fi
if grep -q -P '\t(SURVIVED|STALE)\t' "$results"; then exit 1; fi
exit 0
