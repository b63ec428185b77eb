#!/bin/sh
# Regenerates papers/lp_rule.md: region sizes of --rule lp against --rule primitive on the objects
# of papers/reproduction.md (settings of papers/run_reproduction.sh) and on real meshes.
#   papers/run_lp_rule.sh          (from the repository root; the run time is in the document)
# Needs: the CLI built in build (or BUILD=dir), Debian's /usr/bin/python3 with numpy, the real
# meshes in $BUILD/test-data (scripts/fetch_test_data.sh). Objects and RESULT.json go to $WORK.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
WORK=${WORK:-$BUILD/lp_rule}
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" --target certgrasp_cli
mkdir -p "$WORK"
/usr/bin/python3 papers/make_objects.py "$WORK" > "$WORK/objects.txt"
/usr/bin/python3 papers/lp_rule.py "$WORK" papers/lp_rule.md "$BUILD/certgrasp" "$BUILD/test-data"
