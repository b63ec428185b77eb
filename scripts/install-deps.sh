#!/usr/bin/env bash
# Installs the Debian 12 packages certgrasp needs to build, test and benchmark (run as root).
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libboost-dev   # exact geometry (CGAL dD, GMP)
  libqhull-dev                                                   # float hull engine (qhull)
  nlohmann-json3-dev libcli11-dev                                # JSON output, command line
  libgtest-dev libgmock-dev libbenchmark-dev                     # tests and benchmarks
  libcdd-dev                                                     # tests: cddlib (GMP rationals) hull oracle
  pybind11-dev python3-dev python3-numpy                         # Python module (python/)
  python3-matplotlib                                             # certgrasp render (PNG pictures)
  python3-mypy                                                   # Python type stubs (stubgen) and their check
  python3-nbclient python3-ipykernel                             # the notebook display test (a real kernel)
  python3-distributed python3-dask                               # certgrasp.dataset (Dask distributed)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
