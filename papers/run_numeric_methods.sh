#!/bin/sh
# Regenerates papers/numeric_methods.md.
#   papers/run_numeric_methods.sh        (from the repository root; the run time is in the document)
# Needs: the Python module built in build (or BUILD=dir), CGAL's demo meshes (fetched by
# scripts/fetch_test_data.sh into $BUILD/test-data), Debian's qhull-bin, python3-numpy,
# python3-scipy and python3-cvxopt.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
GRASPS=${GRASPS:-1000}
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD"
[ -f "$BUILD/test-data/fandisk.off" ] || scripts/fetch_test_data.sh "$BUILD/test-data"
CERTGRASP_PYTHON_DIR="$BUILD/python" /usr/bin/python3 papers/numeric_methods.py "$BUILD/test-data" \
    papers/numeric_methods.md --grasps "$GRASPS"
