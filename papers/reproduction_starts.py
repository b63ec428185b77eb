#!/usr/bin/python3
"""Several starting grasps per figure of the reproduction, and the dp sweep of Fig. 8.

  /usr/bin/python3 papers/reproduction_starts.py WORK OUT_DIR [--seeds 1,2,3,4,5]

WORK holds the objects of papers/make_objects.py (parallelepiped.off, workpiece.off); OUT_DIR
receives starts.csv and the dp-sweep plot (PNG and PDF). The module is imported from
$CERTGRASP_PYTHON_DIR (default build/python). Every region here is certified (filtered mode, the
default `primitive` rule); papers/reproduction_report.py turns starts.csv into the tables of
papers/reproduction.md.

Per seed, one starting grasp per object is synthesized as in papers/run_reproduction.sh (hard
finger, m = 8, 4 fingers, 8 restarts; the box with mu = 0.2, the workpiece with mu = 0.3); seeds
that give a grasp already found are reported and skipped. Then, per start:
  fig3   box, hard, mu = 0.2, kappa = 2, Q_r = 0.05: nominal and minimal regions;
  fig4   box, mu = 0.3, Q_r = 0.03, SFL (mu_l = 0.5) and hard, same start;
  fig8   workpiece, hard, mu = 0.3, Q_r = 0.05: nominal, theta = 3 deg, and theta = 3 deg with
         dp in DP_SWEEP (mesh units).
Each in two conventions: `paper` (rho = 1, mu_l = 0.5 mesh units) and `size-free` (rho = the
object's radius, rho="auto"; mu_l = 0.5 rho), in which no length of the object enters the model.
"""
import argparse
import csv
import os
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(HERE, "..", "build", "python")))
import certgrasp  # noqa: E402
from figure_files import save  # noqa: E402

DP_SWEEP = ("0", "0.05", "0.1", "0.2", "0.3", "0.5")
FIELDS = ("figure", "convention", "seed", "contacts", "setting", "q_s", "q_r", "mu_used", "dp",
          "faces", "areas", "empty_reasons", "seconds")


def face_areas(mesh):
    v, f = mesh.vertices, mesh.faces
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def starts(obj, mu, seeds):
    out = []
    for seed in seeds:
        s = certgrasp.synthesize(obj, certgrasp.hard_finger(mu=mu, edges=8), 4, seed=seed, restarts=8)
        c = [int(x) for x in s.grasps[0].contacts]
        if sorted(c) in [sorted(x) for _, x in out]:
            print(f"seed {seed}: the same grasp as an earlier seed, skipped", file=sys.stderr)
            continue
        out.append((seed, c))
    return out


def row(writer, figure, convention, seed, contacts, setting, result, region_set, areas, mu_used, dp, seconds):
    regs = [list(r) for r in region_set.regions]
    writer.writerow({
        "figure": figure, "convention": convention, "seed": seed, "contacts": " ".join(map(str, contacts)),
        "setting": setting, "q_s": f"{result.q_s:.6g}", "q_r": f"{result.q_r:.6g}", "mu_used": mu_used, "dp": dp,
        "faces": " ".join(str(len(r)) for r in regs),
        "areas": " ".join(f"{float(areas[r].sum()):.6g}" for r in regs),
        "empty_reasons": "; ".join(sorted({x for x in region_set.empty_reasons if x})),
        "seconds": f"{seconds:.3g}"})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("out")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    t0 = time.time()
    box_path, part_path = (os.path.join(args.work, n) for n in ("parallelepiped.off", "workpiece.off"))
    if not (os.path.exists(box_path) and os.path.exists(part_path)):
        subprocess.run([sys.executable, os.path.join(HERE, "make_objects.py"), args.work], check=True,
                       stdout=subprocess.DEVNULL)
    os.makedirs(args.out, exist_ok=True)
    box_mesh, part_mesh = certgrasp.read_mesh(box_path), certgrasp.read_mesh(part_path)
    abox, apart = face_areas(box_mesh), face_areas(part_mesh)
    box1, part1 = certgrasp.GraspObject(box_mesh), certgrasp.GraspObject(part_mesh)
    box_starts, part_starts = starts(box1, "0.2", seeds), starts(part1, "0.3", seeds)
    path = os.path.join(args.out, "starts.csv")
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for convention in ("paper", "size-free"):
            rho = 1 if convention == "paper" else "auto"
            box, part = certgrasp.GraspObject(box_mesh, rho=rho), certgrasp.GraspObject(part_mesh, rho=rho)
            mu_l = Fraction(1, 2) * (1 if convention == "paper" else box.rho)
            for seed, c in box_starts:
                t = time.time()
                r = certgrasp.independent_contact_regions(box, c, certgrasp.hard_finger(mu="0.2", edges=8),
                                                          qr="0.05", kappa=2)
                dt = time.time() - t
                row(w, "fig3", convention, seed, c, "nominal", r, r.nominal, abox, "0.2", "0", dt)
                row(w, "fig3", convention, seed, c, "minimal", r, r.minimal, abox, "0.1", "0", dt)
                for name, model in (("sfl", certgrasp.soft_finger_linear(mu="0.3", mu_torsion=mu_l, edges=8)),
                                    ("hard", certgrasp.hard_finger(mu="0.3", edges=8))):
                    t = time.time()
                    r = certgrasp.independent_contact_regions(box, c, model, qr="0.03")
                    row(w, "fig4", convention, seed, c, name, r, r.nominal, abox, "0.3", "0", time.time() - t)
                print(f"box {convention} seed {seed} done ({time.time() - t0:.0f} s)", file=sys.stderr)
            for seed, c in part_starts:
                hard = certgrasp.hard_finger(mu="0.3", edges=8)
                for dp in DP_SWEEP:
                    t = time.time()
                    r = certgrasp.independent_contact_regions(part, c, hard, qr="0.05", theta=3, dp=dp)
                    dt = time.time() - t
                    if dp == "0":
                        row(w, "fig8", convention, seed, c, "nominal", r, r.nominal, apart, "0.3", "0", dt)
                    row(w, "fig8", convention, seed, c, "normal", r, r.minimal, apart, f"{float(r.minimal.mu):.6g}",
                        dp, dt)
                print(f"workpiece {convention} seed {seed} done ({time.time() - t0:.0f} s)", file=sys.stderr)
    os.replace(tmp, path)
    plot(path, args.out)
    print(f"reproduction_starts: {len(box_starts)} box and {len(part_starts)} workpiece starts, "
          f"{time.time() - t0:.0f} s", file=sys.stderr)


def plot(path, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in csv.DictReader(open(path)) if r["figure"] == "fig8" and r["setting"] == "normal"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for ax, convention in zip(axes, ("paper", "size-free")):
        rs = [r for r in rows if r["convention"] == convention]
        for seed in sorted({r["seed"] for r in rs}, key=int):
            s = sorted([r for r in rs if r["seed"] == seed], key=lambda r: float(r["dp"]))
            ax.plot([float(r["dp"]) for r in s], [sum(map(int, r["faces"].split())) for r in s], marker="o", ms=3,
                    lw=1, alpha=0.7, label=f"start {seed}")
        dps = sorted({float(r["dp"]) for r in rs})
        mean = [np.mean([sum(map(int, r["faces"].split())) for r in rs if float(r["dp"]) == d]) for d in dps]
        ax.plot(dps, mean, "k-", lw=2, label="mean")
        ax.set_xlabel("position uncertainty dp (mesh units)")
        ax.set_title(f"Fig. 8 workpiece, theta = 3 deg ({'rho = 1' if convention == 'paper' else 'rho = radius'})")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("faces in the 4 minimal regions")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, os.path.join(out, "fig8_dp_sweep"))


if __name__ == "__main__":
    main()
