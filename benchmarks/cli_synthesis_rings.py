#!/usr/bin/python3
"""Grasp synthesis on fine meshes: climbs with single neighbour moves against ring moves.

For each mesh, `certgrasp grasp --fingers 4 --mu 0.5 --restarts R --json` runs with
`--move-radius 1` (neighbour moves only) and with the automatic radius (ring moves first); the
table gives the wall time of the search, seconds and accepted moves per climb, float evaluations,
how many distinct climb end points are force closure (`local_optima`) and the best certified Q. The
subdivided elephant (89k faces) is made as in cli_icr_ratio.py, in a scratch directory removed at
the end.

    benchmarks/cli_synthesis_rings.py [--certgrasp build/certgrasp] [--mesh-dir build/test-data] [--restarts 8]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_icr_ratio  # noqa: E402  (the subdivision)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--certgrasp", default="build/certgrasp")
    ap.add_argument("--mesh-dir", default="build/test-data")
    ap.add_argument("--restarts", type=int, default=8)
    args = ap.parse_args()
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    scratch = tempfile.mkdtemp(prefix="certgrasp-synthesis-rings-")
    try:
        cli_icr_ratio.prepare(os.path.join(args.mesh_dir, "elephant.off"), [2], scratch)
        meshes = [("box.off (data/)", os.path.join(source, "data", "box.off")),
                  ("elephant.off", os.path.join(args.mesh_dir, "elephant.off")),
                  ("bunny00.off", os.path.join(args.mesh_dir, "bunny00.off")),
                  ("elephant.off, level 2", os.path.join(scratch, "level2.off"))]
        print("| mesh | faces | moves | search + certification (s) | s per climb | moves per climb | float evaluations "
              "| distinct force-closure end points | best Q |")
        print("|---|---|---|---|---|---|---|---|---|")
        for name, path in meshes:
            for label, radius in (("neighbours (--move-radius 1)", "1"), ("rings (automatic)", "0")):
                out = subprocess.run([args.certgrasp, "grasp", "--mesh", path, "--fingers", "4", "--mu", "0.5",
                                      "--restarts", str(args.restarts), "--move-radius", radius, "--json", "-q"],
                                     stdout=subprocess.PIPE, check=False).stdout
                j = json.loads(out)
                climbs = j["restarts_done"]
                best = j["grasps"][0]["quality"] if j["grasps"] else 0.0
                print("| %s | %s | %s | %.1f | %.2f | %.1f | %d | %d of %d | %.4f |" % (
                    name, format(j["num_points"], ","), label, j["seconds"], j["seconds"] / climbs,
                    j["moves"] / climbs, j["evaluations"], j["local_optima"], climbs, best), flush=True)
    finally:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
