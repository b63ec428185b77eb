#!/usr/bin/python3
"""2D versions of the paper's Fig. 2 and 5: friction cones of a discretized
ellipse in the 3D wrench space (f_x, f_y, tau), plain double geometry (certgrasp is 3D only).

  /usr/bin/python3 papers/fig2_fig5_2d.py OUT_DIR

Ellipse semi-axes 2 and 1 about its centre (rho = 1), 24 boundary points, inward normals,
primitive forces f = n +- mu t (unit normal component, as in eq. 1 with the paper's
normalisation), torque tau = p x f.
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_files import save  # noqa: E402

A, B, N = 2.0, 1.0, 24


def contact(s):
    p = np.array([A * np.cos(s), B * np.sin(s)])
    n = -np.array([np.cos(s) / A, np.sin(s) / B])
    n /= np.linalg.norm(n)
    t = np.array([-n[1], n[0]])
    return p, n, t


def wrench(p, f):
    return np.array([f[0], f[1], p[0] * f[1] - p[1] * f[0]])


def cone(p, n, t, mu):
    return [wrench(p, n + mu * t), wrench(p, n - mu * t)]


def rot(v, a):
    c, s = np.cos(a), np.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def axes3d(ax, title):
    ax.set_xlabel("f_x", fontsize=8, labelpad=6)
    ax.set_ylabel("f_y", fontsize=8)
    ax.set_zlabel("tau (rho = 1)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title, fontsize=9)


def main():
    out = sys.argv[1]
    ss = np.linspace(0, 2 * np.pi, N, endpoint=False)
    # Fig. 2: the ellipse and the cones for mu = 0.2 and 0.4
    fig = plt.figure(figsize=(10, 3.4))
    ax = fig.add_subplot(1, 3, 1)
    e = np.linspace(0, 2 * np.pi, 200)
    ax.plot(A * np.cos(e), B * np.sin(e), "k-", lw=0.8)
    for s in ss:
        p, n, t = contact(s)
        ax.plot(*p, "ko", ms=2)
        ax.arrow(p[0], p[1], 0.25 * n[0], 0.25 * n[1], head_width=0.05, lw=0.5, color="C0")
    ax.set_aspect("equal")
    ax.set_title("a) discretized ellipse, inward normals", fontsize=9)
    ax.set_xlabel("x (length units)", fontsize=8)
    ax.set_ylabel("y", fontsize=8)
    ax.tick_params(labelsize=7)
    for k, mu in enumerate((0.2, 0.4)):
        ax = fig.add_subplot(1, 3, 2 + k, projection="3d")
        for s in ss:
            p, n, t = contact(s)
            w = np.array(cone(p, n, t, mu))
            ax.plot(w[:, 0], w[:, 1], w[:, 2], "-", color="C1", lw=1)
            ax.scatter(w[:, 0], w[:, 1], w[:, 2], s=3, color="k")
        axes3d(ax, f"{'bc'[k]}) primitive wrenches, mu = {mu}")
    fig.tight_layout()
    save(fig, f"{out}/fig2_2d")

    # Fig. 5: one contact, position uncertainty dp = 0.1 and normal uncertainty theta = 3 deg
    p, n, t = contact(ss[3])
    mu = 0.3
    fig = plt.figure(figsize=(8, 3.6))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    for a in np.linspace(0, 2 * np.pi, 36, endpoint=False):
        for r in (0.05, 0.1):
            q = p + r * np.array([np.cos(a), np.sin(a)])
            w = np.array(cone(q, n, t, mu))
            ax.plot(w[:, 0], w[:, 1], w[:, 2], "-", color="0.55", lw=0.5)
    w = np.array(cone(p, n, t, mu))
    ax.plot(w[:, 0], w[:, 1], w[:, 2], "-", color="C3", lw=0.8)
    ax.view_init(elev=5, azim=-20)
    axes3d(ax, "a) |dp| <= 0.1: torque shifts only (grey)")
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    th = np.radians(3)
    for a in np.linspace(-th, th, 13):
        w = np.array(cone(p, rot(n, a), rot(t, a), mu))
        ax.plot(w[:, 0], w[:, 1], w[:, 2], "-", color="0.7", lw=0.6)
    mu_min, mu_max = np.tan(np.arctan(mu) - th), np.tan(np.arctan(mu) + th)
    for m, c, lab in ((mu_min, "C0", "mu_min"), (mu_max, "C2", "mu_max"), (mu, "C3", "nominal")):
        w = np.array(cone(p, n, t, m))
        ax.plot(w[:, 0], w[:, 1], w[:, 2], "-", color=c, lw=1.5, label=lab)
    ax.legend(fontsize=7)
    axes3d(ax, "b) theta = 3 deg: cones between mu_min and mu_max")
    fig.tight_layout()
    save(fig, f"{out}/fig5_2d")
    print(f"fig2_2d.png/.pdf, fig5_2d.png/.pdf: mu = 0.3, theta = 3 deg gives mu_min = {mu_min:.4f}, mu_max = {mu_max:.4f}")


if __name__ == "__main__":
    main()
