#!/usr/bin/python3
"""ICR as whole CLI processes on meshes of 89k to 1.4M faces: growing time and peak memory.

The mesh (default: elephant.off of Debian's libcgal-demo data) is refined by midpoint subdivision,
as in icr_benchmark.cpp: face f becomes faces 4f .. 4f+3, the middle child 4f+3 keeps the
parent's centroid and normal direction, so the start grasp (found on the base mesh by
`certgrasp grasp`) maps to the same grasp on every level. Each level is written to a scratch OFF
file with 17 significant digits (exact round trip of the doubles). Then, alternating,
`certgrasp icr --arith filtered` and `--arith float` run --runs times per level and thread count;
the table gives the medians of the growing time (RESULT.json timings.growing_seconds), of the
whole process's wall time and of its peak resident memory (getrusage of the child), and the
ratios. The scratch directory is removed at the end.

    benchmarks/cli_icr_ratio.py [--certgrasp build/certgrasp] [--mesh build/test-data/elephant.off]
                                [--levels 2,3,4] [--threads 1,2] [--runs 5]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

# `certgrasp grasp --mesh elephant.off --fingers 4 --mu 0.5 --move-radius 1` (seed 1), as cli_quality_ratio.py.
START = [2804, 3280, 3970, 5455]
MODEL = ["--mu", "0.5", "-m", "8", "--alpha", "0.5", "--rule", "primitive"]


def read_off(path):
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    if words[0] != "OFF":
        sys.exit("cli_icr_ratio.py: %s is not an OFF file" % path)
    nv, nf = int(words[1]), int(words[2])
    at = 4
    v = np.array(words[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(words[at])
        if k != 3:
            sys.exit("cli_icr_ratio.py: only triangle meshes are subdivided")
        faces.append([int(words[at + 1]), int(words[at + 2]), int(words[at + 3])])
        at += 4
    return v, np.array(faces, dtype=np.int64)


def subdivide(v, f):
    """Midpoint subdivision; children of face i at rows 4i .. 4i+3, the middle one last."""
    a, b, c = f[:, 0], f[:, 1], f[:, 2]
    edges = np.concatenate([np.stack([a, b], 1), np.stack([b, c], 1), np.stack([c, a], 1)])
    edges.sort(axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    mid = (v[unique[:, 0]] + v[unique[:, 1]]) / 2  # exact: halving a double
    nf = len(f)
    ab, bc, ca = (inverse[:nf] + len(v), inverse[nf:2 * nf] + len(v), inverse[2 * nf:] + len(v))
    children = np.stack([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1),
                         np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)], 1).reshape(-1, 3)
    return np.concatenate([v, mid]), children


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write("OFF\n%d %d 0\n" % (len(v), len(f)))
        np.savetxt(out, v, fmt="%.17g")
        np.savetxt(out, np.concatenate([np.full((len(f), 1), 3), f], 1), fmt="%d")


def prepare(mesh, levels, scratch):
    """Writes level L's mesh to SCRATCH/levelL.off and its face count and start to levelL.txt."""
    global np
    import numpy as np  # only in the child that makes the meshes
    v, f = read_off(mesh)
    start = list(START)
    for level in range(1, max(levels) + 1):
        v, f = subdivide(v, f)
        start = [4 * s + 3 for s in start]
        if level in levels:
            write_off(os.path.join(scratch, "level%d.off" % level), v, f)
            with open(os.path.join(scratch, "level%d.txt" % level), "w") as out:
                out.write("%d %s\n" % (len(f), ",".join(map(str, start))))


def run(cmd, result):
    """Wall seconds, peak RSS (bytes) and RESULT.json's growing seconds of one process."""
    start = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("cli_icr_ratio.py: failed: " + " ".join(cmd))
    with open(result) as f:
        growing = json.load(f)["timings"]["growing_seconds"]
    os.remove(result)
    return wall, usage.ru_maxrss * 1024, growing


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--certgrasp", default="build/certgrasp")
    ap.add_argument("--mesh", default="build/test-data/elephant.off")
    ap.add_argument("--levels", default="2,3,4")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--prepare", metavar="DIR", help=argparse.SUPPRESS)
    args = ap.parse_args()
    levels = [int(x) for x in args.levels.split(",")]
    threads = [int(x) for x in args.threads.split(",")]
    if args.prepare:
        prepare(args.mesh, levels, args.prepare)
        return
    scratch = tempfile.mkdtemp(prefix="certgrasp-icr-ratio-")
    try:
        # The meshes are made by a child process: a forked child's peak RSS (getrusage) counts
        # the parent's memory at the fork, so this process stays small.
        subprocess.run([sys.executable, os.path.abspath(__file__), "--mesh", args.mesh, "--levels", args.levels,
                        "--prepare", scratch], check=True)
        meshes = {}
        for level in levels:
            with open(os.path.join(scratch, "level%d.txt" % level)) as f:
                faces, contacts = f.read().split()
            meshes[level] = (os.path.join(scratch, "level%d.off" % level), int(faces), contacts)
        print("| faces | threads | growing filtered (ms) | growing float (ms) | ratio | wall filtered (s) "
              "| wall float (s) | ratio | peak RSS filtered (MB) | float (MB) | filtered GB per M faces |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        result = os.path.join(scratch, "result.json")
        for level in levels:
            path, faces, contacts = meshes[level]
            for t in threads:
                samples = {"filtered": [], "float": []}
                for _ in range(args.runs):
                    for arith in ("filtered", "float"):
                        cmd = [args.certgrasp, "icr", "--mesh", path, "--contacts", contacts, "--arith", arith,
                               "--threads", str(t), "-q", "--out", result] + MODEL
                        samples[arith].append(run(cmd, result))
                med = {k: [statistics.median(s[i] for s in rows) for i in range(3)] for k, rows in samples.items()}
                fi, fl = med["filtered"], med["float"]
                print("| %s | %d | %.1f | %.1f | %.2fx | %.2f | %.2f | %.2fx | %.0f | %.0f | %.2f |" % (
                    format(faces, ","), t, 1e3 * fi[2], 1e3 * fl[2], fi[2] / fl[2], fi[0], fl[0], fi[0] / fl[0],
                    fi[1] / 1e6, fl[1] / 1e6, fi[1] / 1e9 / (faces / 1e6)), flush=True)
    finally:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
