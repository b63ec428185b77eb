#!/bin/sh
# Regenerates papers/linearisation.md, its CSV files and plots.
#   papers/run_linearisation.sh            (from the repository root; about an hour on a shared 2-core machine; the time of
#   the last run is in papers/linearisation/run_seconds)
# Needs: the build in build-l (or BUILD=dir), the real meshes in build/test-data
# (scripts/fetch_test_data.sh), Debian's /usr/bin/python3 with python3-matplotlib.
# Extra arguments go to the C++ program (e.g. --quick for a smoke run, with OUT=dir MD=file
# so that the committed results are not overwritten).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-l}
TEST_DATA=${TEST_DATA:-build/test-data}
OUT=${OUT:-papers/linearisation}
MD=${MD:-papers/linearisation.md}
[ -f "$TEST_DATA/elephant.off" ] || scripts/fetch_test_data.sh "$TEST_DATA"
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" --target linearisation
mkdir -p "$OUT"
START=$(date +%s)
"$BUILD/papers/linearisation" --data data --test-data "$TEST_DATA" --out "$OUT" "$@" 2> "$OUT/run.log"
echo $(( $(date +%s) - START )) > "$OUT/run_seconds"
/usr/bin/python3 papers/plot_linearisation.py "$OUT" "$MD"
