#!/bin/sh
# Regenerates papers/inclusion_rules.md and papers/inclusion_rules/emptiness_certificates.json.
#   papers/run_inclusion_rules.sh        (from the repository root; the run time is in the document)
# Needs: the Python module and the CLI built in build (or BUILD=dir), Debian's /usr/bin/python3
# with numpy and scipy (python3-scipy). The objects go to $WORK (default $BUILD/inclusion_rules).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
WORK=${WORK:-$BUILD/inclusion_rules}
SAMPLES=${SAMPLES:-1000}
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD"
CERTGRASP_PYTHON_DIR="$BUILD/python" /usr/bin/python3 papers/inclusion_rules.py "$WORK" papers/inclusion_rules.md \
    --samples "$SAMPLES" --cli "$BUILD/certgrasp"
