#!/usr/bin/python3
"""How often the double-precision pipelines of grasp tools are wrong: papers/numeric_methods.md.

  /usr/bin/python3 papers/numeric_methods.py DATA_DIR OUT_MD [--grasps N]

DATA_DIR holds CGAL's demo meshes (scripts/fetch_test_data.sh); data/box.off is the repository's.
The module is imported from $CERTGRASP_PYTHON_DIR (default build/python). Needs Debian's qhull-bin
(the `qhull` program), python3-numpy, python3-scipy and python3-cvxopt. Every number of the
write-up comes from this run.

Part 1 (hull decisions). For each grasp, the primitive wrenches of certgrasp's certified generator
(hard finger, mu = 1/2, m = 8) are rounded to double; that one double set W is decided
  - by certgrasp, exactly (the reference: every double is a rational),
  - by the qhull program with its default options, with `Qt` and with `QJ` (joggle), reading the
    facet normals and offsets it prints (`n`): force closure when the origin is strictly inside
    every facet, Q the smallest distance,
  - by a tolerance test on qhull's default facets: force closure when every distance of the
    origin to a facet exceeds -1e-4 (GraspIt!-style slack).
Part 2 (true cones). Force closure of the true (not linearised) friction cones, decided by a
second-order cone program (cvxopt), against certgrasp's certified sandwich (inner linearisation:
proves force closure; outer: proves its absence).
Part 3 (float regions). ICRs grown in float arithmetic (certgrasp --arith float, the same
algorithm in double), grasps drawn from them and decided exactly.
"""
import argparse
import os
import random
import subprocess
import sys
import time
from fractions import Fraction

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(HERE, "..", "build", "python")))
import certgrasp  # noqa: E402
from binomial import clopper_pearson  # noqa: E402

TOLERANCE = 1e-4
QHULL_VARIANTS = ("default", "Qt", "QJ")


def qhull_facets(points, options):
    """(normals, offsets) printed by the qhull program (`n`: unit outward normal a, offset d with
    a.x + d <= 0 inside), or None when qhull fails (flat or degenerate input)."""
    text = "6\n%d\n" % len(points) + "\n".join(" ".join(repr(float(v)) for v in p) for p in points) + "\n"
    args = ["qhull"] + ([] if options == "default" else [options]) + ["n"]
    r = subprocess.run(args, input=text, capture_output=True, text=True)
    if r.returncode != 0:
        return None
    lines = r.stdout.split("\n")
    count = int(lines[1])
    rows = np.array([[float(v) for v in line.split()] for line in lines[2:2 + count]])
    return rows[:, :6], rows[:, 6]


def float_decision(facets, tolerance=None):
    """(force_closure, Q) from qhull's facets; ('error', nan) when qhull failed."""
    if facets is None:
        return "error", float("nan")
    _, offsets = facets
    distances = -offsets  # the origin's distance inside each facet
    q = float(distances.min())
    fc = q > (-tolerance if tolerance is not None else 0.0)
    return fc, max(q, 0.0)


def random_grasps(n_points, usable, count, rng):
    pool = [i for i in range(n_points) if usable[i]]
    return [tuple(rng.sample(pool, 4)) for _ in range(count)]


def coplanar_grasps(obj, count, rng):
    """Grasps with the contacts in pairs on planar patches (faces with equal exact unit normals):
    symmetric, near-degenerate configurations, where float decisions go wrong most."""
    groups = {}
    for i in range(obj.num_points):
        n = obj.exact_point(i)[1]
        if all(v == 0 for v in n):
            continue
        m = max(abs(v) for v in n)
        groups.setdefault(tuple(v / m for v in n), []).append(i)
    big = [g for g in groups.values() if len(g) >= 2]
    if len(big) < 2:
        return []
    out = set()
    while len(out) < count:
        g1, g2 = rng.sample(big, 2)
        out.add(tuple(rng.sample(g1, 2) + rng.sample(g2, 2)))
    return sorted(out)


def part1(objects, grasps_per_kind, rng):
    model = certgrasp.hard_finger(mu="1/2", edges=8)
    rows = []
    for name, obj in objects:
        usable = [not all(v == 0 for v in n) for n in obj.normals]
        kinds = [("random", random_grasps(obj.num_points, usable, grasps_per_kind, rng))]
        cop = coplanar_grasps(obj, grasps_per_kind, rng)
        if cop:
            kinds.append(("coplanar pairs", cop))
        for kind, grasps in kinds:
            sets = [np.asarray(certgrasp.grasp_wrenches(obj, list(g), model, "filtered").array) for g in grasps]
            ref = certgrasp.wrench_quality_batch(sets, "filtered", exact_values=True)
            status = [ref.status_names[c] for c in ref.status]
            truth_fc = [s == "interior" for s in status]
            truth_q = [float(q) for q in ref.quality]
            stats = {}
            for variant in QHULL_VARIANTS + ("tolerance",):
                stats[variant] = dict(false_fc=0, missed_fc=0, error=0, q_err=[], missed_q=[], false_status={})
            for k, w in enumerate(sets):
                facets = {v: qhull_facets(w, v) for v in QHULL_VARIANTS}
                decisions = {v: float_decision(facets[v]) for v in QHULL_VARIANTS}
                decisions["tolerance"] = float_decision(facets["default"], TOLERANCE)
                for v, (fc, q) in decisions.items():
                    s = stats[v]
                    if fc == "error":
                        s["error"] += 1
                    elif fc and not truth_fc[k]:
                        s["false_fc"] += 1
                        s["false_status"][status[k]] = s["false_status"].get(status[k], 0) + 1
                    elif not fc and truth_fc[k]:
                        s["missed_fc"] += 1
                        s["missed_q"].append(truth_q[k])
                    elif fc and truth_fc[k] and truth_q[k] > 0:
                        s["q_err"].append(abs(q - truth_q[k]) / truth_q[k])
            counts = {s: status.count(s) for s in ("interior", "boundary", "outside", "degenerate")}
            rows.append((name, kind, len(grasps), counts, stats))
    return rows


def socp_force_closure(points, normals, center, mu):
    """Largest margin s of internal forces in the true cones (||f_t|| + s <= mu f_n, f_n >= s,
    sum f_n = 1, G f = 0) and the numerical rank of G (cvxopt's conelp): force closure when
    rank 6 and s > 0."""
    from cvxopt import matrix, solvers
    solvers.options["show_progress"] = False
    n = len(points)
    gmap = np.zeros((6, 3 * n))
    for i, (p, nv) in enumerate(zip(points, normals)):
        nv = nv / np.linalg.norm(nv)
        t1 = np.cross(nv, [1.0, 0, 0] if abs(nv[0]) < 0.9 else [0, 1.0, 0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(nv, t1)
        frame = np.column_stack([nv, t1, t2])
        r = p - center
        gmap[:3, 3 * i:3 * i + 3] = frame
        gmap[3:, 3 * i:3 * i + 3] = np.cross(r, frame.T).T
    rank = int(np.sum(np.linalg.svd(gmap, compute_uv=False) > 1e-9 * np.linalg.norm(gmap)))
    if rank < 6:  # no force closure; conelp needs equality constraints of full rank
        return -1.0, rank, "optimal"
    nx = 3 * n + 1  # forces, then s
    c = np.zeros(nx)
    c[-1] = -1.0
    a = np.zeros((7, nx))
    a[:6, :3 * n] = gmap
    a[6, 0:3 * n:3] = 1.0
    b = np.r_[np.zeros(6), 1.0]
    g_lin = np.zeros((n, nx))
    for i in range(n):
        g_lin[i, 3 * i] = -1.0
        g_lin[i, -1] = 1.0
    g_soc = np.zeros((3 * n, nx))
    for i in range(n):
        g_soc[3 * i, 3 * i] = -mu
        g_soc[3 * i, -1] = 1.0
        g_soc[3 * i + 1, 3 * i + 1] = -1.0
        g_soc[3 * i + 2, 3 * i + 2] = -1.0
    g = np.vstack([g_lin, g_soc])
    h = np.zeros(len(g))
    try:
        sol = solvers.conelp(matrix(c), matrix(g), matrix(h), {"l": n, "q": [3] * n, "s": []}, matrix(a), matrix(b))
    except (ValueError, ArithmeticError) as e:
        return None, rank, f"{type(e).__name__}: {e}"
    if sol["status"] != "optimal":
        return None, rank, sol["status"]
    return float(sol["x"][-1]), rank, "optimal"


def part2(objects, count, rng):
    model = certgrasp.hard_finger(mu="1/2", edges=8)
    rows = []
    for name, obj in objects:
        usable = [not all(v == 0 for v in n) for n in obj.normals]
        grasps = random_grasps(obj.num_points, usable, count, rng)
        batch = certgrasp.grasp_quality_batch(obj, np.array(grasps, dtype=np.int64), model, "filtered",
                                              linearisation="sandwich")
        certifies = [batch.certifies_names[c] for c in batch.certifies]
        pts, nrm = np.asarray(obj.points), np.asarray(obj.normals)
        center = np.array([float(v) for v in obj.center])
        tally = {}
        margins = {"force_closure": [], "not_force_closure": [], "nothing": []}
        for g, cert in zip(grasps, certifies):
            s, rank, st = socp_force_closure(pts[list(g)], nrm[list(g)], center, 0.5)
            if s is None:
                verdict = "solver: " + st
            else:
                verdict = "FC" if (rank == 6 and s > 0) else "not FC"
                margins[cert].append(s)
            tally[(cert, verdict)] = tally.get((cert, verdict), 0) + 1
        rows.append((name, count, tally, margins))
    return rows


def part3(objects, samples, rng):
    model = certgrasp.hard_finger(mu="1/2", edges=8)
    rows = []
    for name, obj in objects:
        s = certgrasp.synthesize(obj, model, 4, seed=1, restarts=4)
        start = [int(c) for c in s.grasps[0].contacts]
        for alpha in ("1/2", "9/10"):
            fl = certgrasp.independent_contact_regions(obj, start, model, alpha=alpha, arith="float")
            ex = certgrasp.independent_contact_regions(obj, start, model, alpha=alpha, arith="filtered")
            regions = [list(map(int, r)) for r in fl.regions]
            grasps = {tuple(rng.choice(r) for r in regions) for _ in range(samples)}
            extra = [[p for p in fr if p not in set(map(int, er))] for fr, er in zip(fl.regions, ex.regions)]
            for _ in range(samples):  # grasps using at least one point only the float regions hold
                if any(extra):
                    i = rng.choice([k for k in range(4) if extra[k]])
                    g = [rng.choice(r) for r in regions]
                    g[i] = rng.choice(extra[i])
                    grasps.add(tuple(g))
            grasps = [g for g in grasps if len(set(g)) == 4]
            batch = certgrasp.grasp_quality_batch(obj, np.array(grasps, dtype=np.int64), model, "filtered",
                                                  exact_values=True)
            qr2 = ex.q_r_squared
            below = sum(1 for c, q2 in zip(batch.status, batch.quality_squared)
                        if batch.status_names[c] != "interior" or Fraction(q2) < qr2)
            rows.append((name, alpha, [len(r) for r in fl.regions], [len(r) for r in ex.regions],
                         sum(len(e) for e in extra), len(grasps), below))
    return rows


def ci(k, n):
    lo, hi = clopper_pearson(k, n)
    return f"{k} ({100 * lo:.2g}-{100 * hi:.2g} %)"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("data")
    ap.add_argument("out_md")
    ap.add_argument("--grasps", type=int, default=1000)
    args = ap.parse_args()
    t0 = time.time()
    repo = os.path.join(HERE, "..")
    meshes = [("box.off (synthetic, short coordinates)", os.path.join(repo, "data", "box.off")),
              ("fandisk.off", os.path.join(args.data, "fandisk.off")),
              ("elephant.off", os.path.join(args.data, "elephant.off")),
              ("bunny00.off", os.path.join(args.data, "bunny00.off"))]
    objects = [(name, certgrasp.load_object(path)) for name, path in meshes]
    # The short parts first; each part has its own generator (the same grasps whatever runs before).
    t = time.time()
    r2 = part2(objects[1:3], args.grasps // 2, random.Random(2))
    t2 = time.time() - t
    t = time.time()
    r3 = part3(objects[:2], args.grasps // 4, random.Random(3))
    t3 = time.time() - t
    t = time.time()
    r1 = part1(objects, args.grasps, random.Random(1))
    t1 = time.time() - t
    write_md(args.out_md, objects, r1, r2, r3, args.grasps, (time.time() - t0, t1, t2, t3))


def write_md(path, objects, r1, r2, r3, grasps, times):
    L = ["# Double-precision grasp pipelines against certified answers\n"]
    L.append(f"Generated by `papers/run_numeric_methods.sh` (`papers/numeric_methods.py`) in {times[0]:.0f} s "
             f"(part 1 {times[1]:.0f} s, part 2 {times[2]:.0f} s, part 3 {times[3]:.0f} s); every number below is "
             "from that run. Meshes: " + ", ".join(f"{n} ({o.num_points} faces)" for n, o in objects) +
             ". Contacts are face centroids with their exact normals, 4 fingers, hard finger, mu = 1/2, "
             "m = 8 cone edges. Counts are given with 95 % Clopper-Pearson intervals of the rate.\n")
    L.append("## 1. Force closure and quality decided on the same double wrenches\n")
    L.append("Each grasp's 32 primitive wrenches (certgrasp's certified generator, rounded to double) are "
             "decided four ways in double precision and once exactly by certgrasp on the very same doubles. "
             "`qhull` is the qhull program of Debian's qhull-bin with its default options, with `Qt` "
             "(triangulated output) and with `QJ` (joggled input), read through `n` (unit facet normals and "
             "offsets); force closure when the origin is strictly inside every facet and Q the least "
             "distance. `tolerance` takes qhull's default facets and accepts force closure when no facet "
             f"has the origin more than {TOLERANCE:g} outside, as tools with a slack do. A *false force "
             "closure* is a grasp a pipeline accepts and the exact answer refuses (the origin outside, on "
             "the boundary, or wrenches of rank < 6); a *missed* one the reverse; *error* means qhull stopped "
             "(for rank-deficient sets). The quality error is |Q_float - Q| / Q over grasps both call force "
             "closure (median and maximum).\n")
    L.append("| mesh | grasps | exact: interior / boundary / outside / degenerate | pipeline | false FC | missed FC | qhull error | Q rel. error median / max |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name, kind, n, counts, stats in r1:
        first = True
        for v in QHULL_VARIANTS + ("tolerance",):
            s = stats[v]
            qe = s["q_err"]
            qtxt = f"{np.median(qe):.1e} / {max(qe):.1e}" if qe else "-"
            head = (f"| {name}, {kind} | {n} | {counts['interior']} / {counts['boundary']} / {counts['outside']} / "
                    f"{counts['degenerate']} ") if first else "| | | "
            L.append(head + f"| {v} | {ci(s['false_fc'], n)} | {ci(s['missed_fc'], n)} | {ci(s['error'], n)} | {qtxt} |")
            first = False
    L.append("")
    missed = [q for *_, stats in r1 for v in QHULL_VARIANTS for q in stats[v]["missed_q"]]
    false_by = {}
    for *_, stats in r1:
        for v in QHULL_VARIANTS + ("tolerance",):
            for st, c in stats[v]["false_status"].items():
                false_by[st] = false_by.get(st, 0) + c
    L.append("What the errors are: the force-closure grasps that qhull's facets call not force closure have an "
             "exact Q between " + (f"{min(missed):.2g} and {max(missed):.2g}" if missed else "- and -") +
             " (the origin inside by less than the rounding of a facet's offset); the false force closures "
             "are, by their exact status: " + (", ".join(f"{st} {c}" for st, c in sorted(false_by.items())) or
                                               "none") +
             ". qhull stops with an error on the sets of rank < 6 (certgrasp reports them `degenerate` with "
             "their exact rank). Joggling (`QJ`) decides randomly perturbed input (qhull's default joggle), "
             "so its Q is that of a slightly different set and near-zero qualities come out with a wrong sign or magnitude (the large maximum "
             "relative errors); the slack accepts grasps whose origin is on or just outside the hull.\n")
    L.append("## 2. True friction cones: an SOCP against the certified sandwich\n")
    L.append("The true cones `|f_t| <= mu f_n` are decided by a second-order cone program (cvxopt's "
             "`conelp`, Debian python3-cvxopt): maximise the margin s of an internal force (`G f = 0`, "
             "`|f_t| + s <= mu f_n`, `f_n >= s`, `sum f_n = 1`); force closure when the grasp map has numerical "
             "rank 6 and s > 0. certgrasp's sandwich proves force closure with the inner (inscribed) "
             "linearisation and proves its absence with the outer (circumscribed) one; between them it says "
             "nothing. Where the two disagree the sandwich is right: each of its verdicts is an exact proof "
             "about the true cones (docs/design.md section 6), the SOCP's is a double-precision optimum with "
             "a tolerance.\n")
    L.append("| mesh | grasps | sandwich | SOCP: FC | SOCP: not FC | SOCP failed | SOCP margin s (min / max) |")
    L.append("|---|---|---|---|---|---|---|")
    for name, n, tally, margins in r2:
        for cert in ("force_closure", "not_force_closure", "nothing"):
            fc = tally.get((cert, "FC"), 0)
            nfc = tally.get((cert, "not FC"), 0)
            failed = sum(v for (c, verdict), v in tally.items() if c == cert and verdict.startswith("solver"))
            m = margins[cert]
            mtxt = f"{min(m):.2e} / {max(m):.2e}" if m else "-"
            L.append(f"| {name} | {n} | {cert.replace('_', ' ')} | {fc} | {nfc} | {failed} | {mtxt} |")
    L.append("")
    wrong = sum(t.get(("force_closure", "not FC"), 0) + t.get(("not_force_closure", "FC"), 0) for _, _, t, _ in r2)
    L.append(f"The SOCP contradicts a certified verdict on {wrong} grasps. On the grasps the sandwich leaves "
             "open (the true answer lies between the inscribed and the circumscribed cones) the SOCP gives an "
             "answer, which the linearised certificate cannot; certgrasp's way to settle them is a finer "
             "linearisation (more edges m; papers/linearisation.md).\n")
    L.append("## 3. Float ICRs re-checked exactly\n")
    L.append("ICRs grown by the same algorithm in double precision (`arith=\"float\"`, as an ICR code in "
             "double would), from a synthesized start grasp, against the certified regions (`filtered`). "
             "Grasps are drawn with one point per float region (uniformly, and as many again with at least "
             "one point that only the float region holds) and decided exactly; a grasp fails when it is not "
             "force closure or its exact Q is below Q_r.\n")
    L.append("| mesh | alpha | float regions | certified regions | points only in float regions | grasps drawn | failing |")
    L.append("|---|---|---|---|---|---|---|")
    for name, alpha, fs, es, extra, n, below in r3:
        L.append(f"| {name} | {alpha} | {', '.join(map(str, fs))} | {', '.join(map(str, es))} | {extra} | {n} | {ci(below, n)} |")
    L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
