#!/usr/bin/python3
"""Soft-finger gain of Fig. 4 against object size: papers/soft_gain.md and papers/soft_gain/.

  /usr/bin/python3 papers/soft_gain.py WORK [--seeds 1,2,3,4,5]

WORK holds the objects of papers/make_objects.py (written there if missing); the module is
imported from $CERTGRASP_PYTHON_DIR (default build/python); python3-numpy and
python3-matplotlib draw the plot. Every number of the write-up comes from this run.

The paper reports ICRs 42 % larger for a soft finger (SFL) than for a hard one (Fig. 4, mu = 0.3),
without the object's size. With rho = 1 and mu_l = 0.5 a length in mesh units (the paper's
convention as far as it is stated), the torsion a soft finger adds is worth more on a small object
than on a large one. Here the Fig. 4 box (20 x 15 x 10) is scaled by s and the same start faces
are kept; Q_r is half the hard grasp's Q_s at each size, and the same Q_r is used for both models.
Two conventions:
  paper       rho = 1, mu_l = 0.5 (mesh units): the gain depends on size;
  size-free   rho = the object's radius (`rho="auto"`), mu_l = 0.5 rho: every wrench scales by s
              in its force part and its torque part alike, so the gain cannot depend on size.
The gain of one start grasp is the mean over the four regions of (SFL area / hard area - 1).
"""
import argparse
import os
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(HERE, "..", "build", "python")))
import certgrasp  # noqa: E402

SCALES = (0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.35, 0.5, 0.75, 1.0)
PAPER_GAIN = 42.0
BOX_SIZE = 20.0  # the largest side of the unscaled box, mesh units


def face_areas(mesh):
    v, f = mesh.vertices, mesh.faces
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)


def gain(obj, areas, contacts, size_free):
    """(gain in %, per-region areas hard, SFL, Q_r) for one start grasp on one object."""
    hard = certgrasp.hard_finger(mu="0.3", edges=8)
    mu_l = Fraction(1, 2) * obj.rho if size_free else Fraction(1, 2)
    sfl = certgrasp.soft_finger_linear(mu="0.3", mu_torsion=mu_l, edges=8)
    rh = certgrasp.independent_contact_regions(obj, contacts, hard, alpha="1/2")
    # The same Q_r for the soft finger (rounded up: never below the hard run's).
    rs = certgrasp.independent_contact_regions(obj, contacts, sfl, qr=sqrt_upper(rh.q_r_squared))
    ah = [float(areas[list(r)].sum()) for r in rh.regions]
    asf = [float(areas[list(r)].sum()) for r in rs.regions]
    return 100.0 * float(np.mean([s / h - 1 for s, h in zip(asf, ah)])), ah, asf, rh.q_r


def sqrt_upper(q2):
    """A rational at least sqrt(q2) and within a relative 1e-12 of it (the soft run's Q_r: never
    below the hard run's, so the comparison does not favour the soft finger)."""
    x = Fraction(float(np.sqrt(float(q2)))).limit_denominator(10 ** 15)
    while x * x < q2:
        x += x / 10 ** 12
    return str(x)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    t0 = time.time()
    os.makedirs(args.work, exist_ok=True)
    box_path = os.path.join(args.work, "parallelepiped.off")
    if not os.path.exists(box_path):
        subprocess.run([sys.executable, os.path.join(HERE, "make_objects.py"), args.work], check=True,
                       stdout=subprocess.DEVNULL)
    base = certgrasp.read_mesh(box_path)
    box = certgrasp.GraspObject(base)
    starts = []
    for seed in seeds:
        s = certgrasp.synthesize(box, certgrasp.hard_finger(mu="0.3", edges=8), 4, seed=seed, restarts=8)
        starts.append([int(c) for c in s.grasps[0].contacts])
    rows = []
    for scale in SCALES:
        mesh = certgrasp.Mesh(base.vertices * scale, base.faces)
        areas = face_areas(mesh)
        for convention in ("paper", "size-free"):
            obj = certgrasp.GraspObject(mesh, rho=1 if convention == "paper" else "auto")
            for seed, contacts in zip(seeds, starts):
                g, ah, asf, qr = gain(obj, areas, contacts, convention == "size-free")
                rows.append(dict(scale=scale, convention=convention, seed=seed, gain=g, hard=ah, sfl=asf,
                                 qr=qr, rho=float(obj.rho)))
                print(f"scale {scale} {convention} seed {seed}: gain {g:.1f} %", file=sys.stderr)
    out_dir = os.path.join(HERE, "soft_gain")
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "soft_gain.csv"), "w") as f:
        f.write("scale,size,convention,seed,rho,q_r,gain_percent,hard_areas,sfl_areas\n")
        for r in rows:
            f.write(f"{r['scale']},{BOX_SIZE * r['scale']:g},{r['convention']},{r['seed']},{r['rho']:.6g},"
                    f"{r['qr']:.6g},{r['gain']:.3f},{' '.join(f'{a:.6g}' for a in r['hard'])},"
                    f"{' '.join(f'{a:.6g}' for a in r['sfl'])}\n")
    plot(rows, seeds, os.path.join(out_dir, "soft_gain"))
    write_md(os.path.join(HERE, "soft_gain.md"), rows, seeds, starts, time.time() - t0)


def summary(rows, convention):
    out = []
    for scale in SCALES:
        g = [r["gain"] for r in rows if r["scale"] == scale and r["convention"] == convention]
        out.append((scale, float(np.mean(g)), min(g), max(g)))
    return out


def plot(rows, seeds, stem):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6.4, 4.6), dpi=150)
    ax = fig.add_subplot()
    for convention, style in (("paper", "o-"), ("size-free", "s--")):
        s = summary(rows, convention)
        x = [BOX_SIZE * sc for sc, _, _, _ in s]
        mean = [m for _, m, _, _ in s]
        lo = [m - a for _, m, a, _ in s]
        hi = [b - m for _, m, _, b in s]
        label = ("rho = 1, mu_l = 0.5 (mesh units)" if convention == "paper"
                 else "rho = object radius, mu_l = 0.5 rho (size-free)")
        ax.errorbar(x, mean, yerr=[lo, hi], fmt=style, capsize=3, label=label)
    ax.axhline(PAPER_GAIN, color="grey", linestyle=":", label=f"paper, Fig. 4: {PAPER_GAIN:g} %")
    ax.set_xscale("log")
    ax.set_xticks([1, 2, 3, 4, 7, 10, 15, 20])
    ax.set_xticklabels(["1", "2", "3", "4", "7", "10", "15", "20"])
    ax.set_xlabel("box size: largest side (mesh units; 20 x 15 x 10 scaled)")
    ax.set_ylabel("soft-finger gain: mean of SFL / hard region area - 1 (%)")
    ax.set_title(f"Fig. 4 setting, mu = 0.3, Q_r = Q_s(hard) / 2; mean and range over {len(seeds)} starts",
                 fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(stem + ".png")
    fig.savefig(stem + ".pdf")


def write_md(path, rows, seeds, starts, seconds):
    L = ["# Soft-finger gain against object size (Fig. 4)\n"]
    L.append(f"Generated by `papers/run_soft_gain.sh` (`papers/soft_gain.py`) in {seconds:.0f} s; every number "
             "below is from that run (`soft_gain/soft_gain.csv`).\n")
    L.append("""The paper finds the regions of a soft finger (SFL) 42 % larger than a hard finger's (Fig. 4,
mu = 0.3) and does not give the object's size. With rho = 1 and mu_l = 0.5 a length in mesh
units, the torsion that the soft finger adds competes with torques of friction forces over lever
arms of the object's size, so its worth changes with the size. Here the Fig. 4 box (20 x 15 x 10)
is scaled by s, the same start faces are kept (synthesized on the unscaled box, hard finger,
mu = 0.3, m = 8, seeds """ + ", ".join(map(str, seeds)) + """: faces """ +
             "; ".join(",".join(map(str, c)) for c in starts) + """), Q_r is half the hard grasp's Q_s
at each size, the same for both models, and the regions are certgrasp's certified ones (primitive
rule, filtered arithmetic). The gain of a start grasp is the mean over the four regions of
(SFL area / hard area - 1).

In the size-free convention (rho = the object's radius, `rho="auto"`, and mu_l = 0.5 rho) scaling
the object scales every wrench's force and torque parts alike, so regions, and the gain, do not
change with size; the table shows it.

![soft gain against size](soft_gain/soft_gain.png)

(Also as PDF: `soft_gain/soft_gain.pdf`.)

| box size (largest side) | gain, rho = 1, mu_l = 0.5: mean (min, max) | gain, size-free: mean (min, max) |
|---|---|---|""")
    p = summary(rows, "paper")
    f = summary(rows, "size-free")
    for (sc, m, a, b), (_, m2, a2, b2) in zip(p, f):
        L.append(f"| {BOX_SIZE * sc:g} | {m:.1f} % ({a:.1f}, {b:.1f}) | {m2:.1f} % ({a2:.1f}, {b2:.1f}) |")
    L.append("")
    cross = None
    for (s1, m1, _, _), (s2, m2, _, _) in zip(p, p[1:]):
        if (m1 - PAPER_GAIN) * (m2 - PAPER_GAIN) <= 0 and m1 != m2:
            cross = BOX_SIZE * (s1 + (PAPER_GAIN - m1) * (s2 - s1) / (m2 - m1))
    if cross is not None:
        L.append(f"With rho = 1 and mu_l = 0.5 the mean gain equals the paper's {PAPER_GAIN:g} % near a box of "
                 f"largest side {cross:.2g} mesh units (linear interpolation between the sizes measured); the "
                 "paper's number therefore says as much about the units of its object as about the contact "
                 "model. In the size-free convention the gain is one number for the shape and the grasp.\n")
    else:
        L.append(f"With rho = 1 and mu_l = 0.5 the mean gain does not reach the paper's {PAPER_GAIN:g} % at the "
                 "sizes measured.\n")
    with open(path, "w") as fh:
        fh.write("\n".join(L))


if __name__ == "__main__":
    main()
