#!/usr/bin/python3
"""Renders ICR regions from `certgrasp icr --out RESULT.json` on the mesh (matplotlib, no
certgrasp needed): one colour per finger's region, the starting faces in black.

  /usr/bin/python3 papers/render_regions.py MESH.off RESULT.json OUT.png [--set regions|nominal_regions|maximal_regions]
      [--title TEXT] [--elev 25 --azim -60] [--views 2]

With --views 2 the object is drawn from two opposite sides (so regions on hidden faces show).
"""
import argparse
import json

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

COLOURS = [(0.85, 0.15, 0.15), (0.15, 0.55, 0.15), (0.15, 0.35, 0.85), (0.9, 0.6, 0.0),
           (0.6, 0.2, 0.7), (0.0, 0.65, 0.65)]


def read_off(path):
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if line:
                tokens.extend(line.split())
    assert tokens[0] == "OFF"
    nv, nf = int(tokens[1]), int(tokens[2])
    pos = 4
    V = np.array(tokens[pos:pos + 3 * nv], float).reshape(nv, 3)
    pos += 3 * nv
    F = []
    for _ in range(nf):
        k = int(tokens[pos])
        F.append([int(t) for t in tokens[pos + 1:pos + 1 + k]])
        pos += 1 + k
    return V, np.array(F)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("result")
    ap.add_argument("out")
    ap.add_argument("--set", default="regions")
    ap.add_argument("--title", default="")
    ap.add_argument("--elev", type=float, default=28)
    ap.add_argument("--azim", type=float, default=-60)
    ap.add_argument("--views", type=int, default=2)
    a = ap.parse_args()
    V, F = read_off(a.mesh)
    r = json.load(open(a.result))
    regions = r[a.set]
    colours = np.tile(np.array([0.82, 0.82, 0.82]), (len(F), 1))
    for i, reg in enumerate(regions):
        for f in reg:
            colours[f] = COLOURS[i % len(COLOURS)]
    for c in r["contacts"]:
        colours[c] = (0, 0, 0)
    # simple Lambert shading
    tri = V[F]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    fig = plt.figure(figsize=(3.2 * a.views, 3.2), dpi=90)
    for v in range(a.views):
        ax = fig.add_subplot(1, a.views, v + 1, projection="3d")
        elev, azim = (a.elev, a.azim) if v == 0 else (-a.elev, a.azim + 180)
        e, z = np.radians(elev), np.radians(azim)
        light = np.array([np.cos(e) * np.cos(z), np.cos(e) * np.sin(z), np.sin(e)])
        shade = 0.45 + 0.55 * np.abs(n @ light)
        col = np.clip(colours * shade[:, None], 0, 1)
        pc = Poly3DCollection(tri, facecolors=col, edgecolors="none", linewidths=0)
        ax.add_collection3d(pc)
        lo, hi = V.min(0), V.max(0)
        mid, half = (lo + hi) / 2, (hi - lo).max() / 2
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
    sizes = [len(x) for x in regions]
    fig.suptitle((a.title + "\n" if a.title else "") + "faces per region: " + " ".join(map(str, sizes)),
                 fontsize=8)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.88, wspace=0)
    fig.savefig(a.out, dpi=90)


if __name__ == "__main__":
    main()
