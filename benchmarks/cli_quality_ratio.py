#!/usr/bin/python3
"""Whole-process certified quality against qhull, on the same wrenches, side by side.

For each grasp (a mesh, four contact indices, a model) the wrenches are dumped once by
`certgrasp quality --dump-wrenches` (exact rationals); the same wrenches rounded to double go to
qhull's own program, `qhull Qt n` (Debian package qhull-bin), which is what a float pipeline
runs. Then, alternating, each command runs --runs times; the table gives the median wall times
and their ratio. Temporary files live in a scratch directory that is removed at the end.

    benchmarks/cli_quality_ratio.py [--certgrasp build/certgrasp] [--mesh-dir build/test-data] [--runs 7]
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

# Grasps found by `certgrasp grasp --mesh M --fingers 4 --mu 0.5 --move-radius 1` (seed 1).
GRASPS = [("ellipsoid.off", "1228,1292,2540,2727"), ("elephant.off", "2804,3280,3970,5455")]
MODELS = [("hard m = 8", ["--mu", "0.5", "-m", "8"]),
          ("hard m = 16", ["--mu", "0.5", "-m", "16"]),
          ("SFE J8 K3", ["--mu", "0.5", "--model", "sfe", "--mu-torsion", "0.2", "--J", "8", "--K", "3"])]


def wall(cmd, stdin=None):
    start = time.perf_counter()
    with open(stdin, "rb") if stdin else open(os.devnull, "rb") as f:
        subprocess.run(cmd, stdin=f, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--certgrasp", default="build/certgrasp")
    ap.add_argument("--mesh-dir", default="build/test-data")
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    if shutil.which("qhull") is None:
        sys.exit("cli_quality_ratio.py: qhull's program is missing (apt-get install qhull-bin)")
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    scratch = tempfile.mkdtemp(prefix="certgrasp-cli-ratio-")
    try:
        print("| grasp | model | wrenches | certgrasp quality (s) | qhull Qt n (s) | ratio |")
        print("|---|---|---|---|---|---|")
        for mesh, contacts in GRASPS:
            path = os.path.join(source, "data", mesh) if mesh == "ellipsoid.off" else os.path.join(args.mesh_dir, mesh)
            for name, opts in MODELS:
                exact = os.path.join(scratch, "w.txt")
                subprocess.run([args.certgrasp, "quality", "--mesh", path, "--contacts", contacts, "-q",
                                "--dump-wrenches", exact] + opts, stdout=subprocess.DEVNULL, check=True)
                rows = [line.split()[-6:] for line in open(exact) if line.strip() and not line.startswith("#")]
                doubles = os.path.join(scratch, "w.qh")
                with open(doubles, "w") as f:
                    f.write("6\n%d\n" % len(rows))
                    for r in rows:
                        f.write(" ".join(repr(float(Fraction(x))) for x in r) + "\n")
                ours, theirs = [], []
                for _ in range(args.runs):
                    ours.append(wall([args.certgrasp, "quality", "--wrenches", exact, "-q"]))
                    theirs.append(wall(["qhull", "Qt", "n"], stdin=doubles))
                a, b = statistics.median(ours), statistics.median(theirs)
                print("| %s | %s | %d | %.4f | %.4f | %.1fx |" % (mesh, name, len(rows), a, b, a / b))
    finally:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
