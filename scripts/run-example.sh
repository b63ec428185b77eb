#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and computes the certified quality of a
# bundled 4-finger grasp on the bundled box mesh, then of a wrench set with its origin exactly on
# the hull boundary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/certgrasp quality --mesh data/box.off --contacts "$(cat data/box_grasp.txt)" --model hard --mu 1/2 --edges 8
build/certgrasp quality --wrenches data/boundary_wrenches.txt --cross-check
