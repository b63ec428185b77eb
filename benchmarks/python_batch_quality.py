#!/usr/bin/python3
"""Python batch quality: filtered (certified) against float per grasp, side by side.

For each mesh, G random 4-contact grasps (numpy seed 1, distinct points) are labelled by
`certgrasp.grasp_quality_batch` in filtered and in float mode, alternating, --runs times; the
table gives the median milliseconds per grasp and the ratio, for all grasps and for the
force-closure ones alone (taken from the first filtered run), with 1 and 2 threads, and the loop
of single `grasp_quality` calls for comparison. Needs the package built into build/python.

    /usr/bin/python3 benchmarks/python_batch_quality.py [--build build] [--mesh-dir build/test-data]
        [--grasps 400] [--runs 5]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--mesh-dir", default="build/test-data")
    ap.add_argument("--grasps", type=int, default=400)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    sys.path.insert(0, os.path.join(args.build, "python"))
    import certgrasp

    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    meshes = [("ellipsoid.off", os.path.join(source, "data", "ellipsoid.off")),
              ("elephant.off", os.path.join(args.mesh_dir, "elephant.off")),
              ("bunny00.off", os.path.join(args.mesh_dir, "bunny00.off"))]
    model = certgrasp.hard_finger(mu="1/2", edges=8)
    print("| mesh | grasps | force closure | threads | filtered (ms/grasp) | float (ms/grasp) | ratio "
          "| outside by intervals | loop of grasp_quality, filtered (ms/grasp) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, path in meshes:
        obj = certgrasp.load_object(path)
        rng = np.random.default_rng(1)
        grasps = np.array([rng.choice(obj.num_points, 4, replace=False) for _ in range(args.grasps)])
        first = certgrasp.grasp_quality_batch(obj, grasps, model, "filtered", threads=1)
        fc = grasps[first.force_closure]
        loop = grasps[: min(40, len(grasps))]
        t = time.perf_counter()
        for g in loop:
            certgrasp.grasp_quality(obj, [int(x) for x in g], model)
        loop_ms = 1e3 * (time.perf_counter() - t) / len(loop)
        for label, rows in (("all", grasps), ("force closure only", fc)):
            if len(rows) == 0:
                continue
            for threads in (1, 2):
                times = {"filtered": [], "float": []}
                for _ in range(args.runs):
                    for arith in ("filtered", "float"):
                        t = time.perf_counter()
                        b = certgrasp.grasp_quality_batch(obj, rows, model, arith, threads=threads)
                        times[arith].append(1e3 * (time.perf_counter() - t) / len(rows))
                        if arith == "filtered":
                            by_intervals = int(b.by_intervals.sum())
                fi, fl = statistics.median(times["filtered"]), statistics.median(times["float"])
                print("| %s | %d (%s) | %d | %d | %.2f | %.2f | %.2fx | %d | %s |" % (
                    name, len(rows), label, int(first.force_closure.sum()) if label == "all" else len(rows), threads,
                    fi, fl, fi / fl, by_intervals, "%.2f" % loop_ms if label == "all" and threads == 1 else "-"),
                    flush=True)


if __name__ == "__main__":
    main()
