#!/bin/sh
# Regenerates papers/soft_gain.md and papers/soft_gain/ (CSV, PNG, PDF).
#   papers/run_soft_gain.sh        (from the repository root; the run time is in the document)
# Needs: the Python module built in build (or BUILD=dir), Debian's /usr/bin/python3 with numpy
# and matplotlib. The objects go to $WORK (default $BUILD/soft_gain).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
WORK=${WORK:-$BUILD/soft_gain}
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD"
CERTGRASP_PYTHON_DIR="$BUILD/python" /usr/bin/python3 papers/soft_gain.py "$WORK"
