#!/usr/bin/env bash
# The README's test command: installs dependencies, builds, fetches the real test meshes from
# Debian's libcgal-demo package, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
scripts/fetch_test_data.sh build/test-data
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900
