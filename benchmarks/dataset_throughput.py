#!/usr/bin/python3
"""Grasps labelled per second by certgrasp.dataset with 1 and 2 LocalCluster workers, side by side
in one run, and the per-grasp cost split (mesh loading, certified labels, float labels).

  CERTGRASP_PYTHON_DIR=build/python /usr/bin/python3 benchmarks/dataset_throughput.py \\
      build/test-data [--grasps 200] [--repeat 2]

Objects: the real meshes of CGAL's demo data in DATA_DIR (scripts/fetch_test_data.sh) that are
closed: anchor, couplingdown, joint, spool, elephant, fandisk, bunny00. Each configuration labels
them into a fresh folder; the wall time includes the cluster's start. The split is summed from
the per-object timings of the manifest (measured inside the tasks)."""
import argparse
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.environ.get("CERTGRASP_PYTHON_DIR", "build/python"))
from certgrasp import dataset  # noqa: E402

NAMES = ["anchor.off", "couplingdown.off", "joint.off", "spool.off", "elephant.off", "fandisk.off", "bunny00.off"]


def run(files, grasps, workers):
    settings = dataset.default_settings(grasps_per_object=grasps, seed=1)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        m = dataset.label_dataset(files, out, settings, workers=workers)
        wall = time.perf_counter() - t0
    split = {k: sum(o["seconds"].get(k, 0) for o in m["objects"].values()) for k in ("load", "certified", "float", "total")}
    n = sum(o.get("grasps", 0) for o in m["objects"].values())
    return wall, n, split


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("data")
    ap.add_argument("--grasps", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    files = [os.path.join(args.data, n) for n in NAMES]
    results = {}
    for rep in range(args.repeat):
        for workers in (1, 2):
            wall, n, split = run(files, args.grasps, workers)
            results.setdefault(workers, []).append((wall, n, split))
    best = {w: min(r, key=lambda x: x[0]) for w, r in results.items()}
    print(f"{len(files)} objects x {args.grasps} grasps (hard finger, mu 1/2, m 8, 4 fingers); best of {args.repeat}")
    for w, (wall, n, split) in best.items():
        print(f"  {w} worker(s): {wall:.2f} s wall, {n / wall:.1f} grasps/s; per grasp: load "
              f"{1e3 * split['load'] / n:.2f} ms, certified {1e3 * split['certified'] / n:.2f} ms, "
              f"float {1e3 * split['float'] / n:.2f} ms (task total {1e3 * split['total'] / n:.2f} ms)")
    r = best[2][0] and best[1][0] / best[2][0]
    print(f"  speed-up 2 workers / 1 worker: {r:.2f}x")
    print(json.dumps({str(w): {"wall": b[0], "grasps": b[1], "split": b[2]} for w, b in best.items()}))


if __name__ == "__main__":
    main()
