#!/usr/bin/python3
"""The readings of Algorithm 1, step 4d, side by side: papers/inclusion_rules.md.

  /usr/bin/python3 papers/inclusion_rules.py WORK OUT_MD [--samples N]

WORK holds the objects of papers/make_objects.py (written there if missing) and the module is
imported from $CERTGRASP_PYTHON_DIR (default build/python). Needs Debian's python3-numpy and
python3-scipy (linprog, for the support of the emptiness certificate; the certificate itself is
solved and checked in rationals). Every number of the write-up comes from this run.

Readings of step 4d for region i (W: the start grasp's primitive wrenches, P = CH(W), F(i): the
facets of P through some primitive w_ij of contact i, H_k = {x : a_k.x > Q_r |a_k|}, and for a
primitive w_ij on the boundary S_ij = intersection of H_k over the facets k through w_ij):

  paper      some wrench of p_s in S_i = intersection of H_k over F(i)   (the sentence as printed)
  primitive  every S_ij holds some wrench of p_s                         (certgrasp's default)
  same-j     some j with w_sj in S_ij (the j of the point and of the zone the same)
  union      some wrench of p_s in some S_ij

Status: `paper` is proven empty beyond the start point by an exact certificate (rationals mu_k >=
0, sum 1, sum mu_k a_k = 0: then sum mu_k a_k.x = 0 for every x, while x in every H_k would make it
positive); `primitive` is certified (docs/design.md P4.3; here also re-checked on sampled grasps);
`same-j` and `union` are not, shown by grasps drawn from their regions whose exact quality is below
Q_r or that are not force closure at all, re-checked by the exact engine alone.
"""
import argparse
import json
import os
import random
import subprocess
import sys
import time
from collections import deque
from fractions import Fraction

import numpy as np
from scipy.optimize import linprog

HERE = os.path.dirname(os.path.abspath(__file__))
SEEDS = (1, 2, 3)
sys.path.insert(0, os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(HERE, "..", "build", "python")))
import certgrasp  # noqa: E402
from binomial import clopper_pearson  # noqa: E402


def exact_solve(columns, rhs):
    """A solution x of sum_c x_c columns[c] = rhs in rationals (Gauss-Jordan), or None when the
    system has none. Free variables are set to 0."""
    rows = len(rhs)
    m = [[columns[c][r] for c in range(len(columns))] + [rhs[r]] for r in range(rows)]
    pivots = []
    r = 0
    for c in range(len(columns)):
        p = next((i for i in range(r, rows) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        inv = 1 / m[r][c]
        m[r] = [v * inv for v in m[r]]
        for i in range(rows):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r])]
        pivots.append(c)
        r += 1
        if r == rows:
            break
    if any(all(v == 0 for v in row[:-1]) and row[-1] != 0 for row in m):
        return None
    x = [Fraction(0)] * len(columns)
    for i, c in enumerate(pivots):
        x[c] = m[i][-1]
    return x


def emptiness_certificate(normals):
    """Rationals mu >= 0 with sum mu = 1 and sum mu_k a_k = 0 exactly (a_k: the exact facet
    normals), found on the support of a double LP and verified in rationals; None if none."""
    a = scaled_normals(normals)
    unit = a / np.linalg.norm(a, axis=1)[:, None]
    k = len(normals)
    res = linprog(np.zeros(k), A_eq=np.vstack([unit.T, np.ones(k)]), b_eq=np.r_[np.zeros(6), 1.0],
                  bounds=[(0, None)] * k, method="highs-ds")
    if res.status != 0:
        return None
    support = [i for i in np.argsort(-res.x) if res.x[i] > 1e-13][:7]
    cols = [list(normals[i]) + [Fraction(1)] for i in support]
    sol = exact_solve(cols, [Fraction(0)] * 6 + [Fraction(1)])
    if sol is None or any(v < 0 for v in sol):
        return None
    mu = dict(zip(support, sol))
    # The proof's conditions, checked in rationals.
    assert sum(mu.values()) == 1 and all(v >= 0 for v in mu.values())
    for c in range(6):
        assert sum(v * normals[i][c] for i, v in mu.items()) == 0
    return {int(i): v for i, v in mu.items() if v != 0}


def point_wrenches(obj, model):
    """Per point: its certified primitive wrenches as doubles (k x 6); None for unusable points."""
    out = []
    for p in range(obj.num_points):
        try:
            out.append(np.asarray(certgrasp.grasp_wrenches(obj, [p], model, "filtered").array))
        except certgrasp.InputError:
            out.append(None)
    return out


def grow(obj, start, wrenches, admits):
    """Breadth-first region from `start` over the neighbour graph, keeping the points admits()."""
    region, seen, queue = [start], {start}, deque([start])
    while queue:
        h = queue.popleft()
        for s in obj.neighbours(h):
            if s in seen:
                continue
            seen.add(s)
            if wrenches[s] is not None and admits(wrenches[s]):
                region.append(s)
                queue.append(s)
    return region


def scaled_normals(normals):
    """Each exact facet normal divided by its largest component (exactly, so the half-spaces are
    the same), then rounded to double: the raw rationals can exceed the double range."""
    out = []
    for n in normals:
        m = max(abs(v) for v in n)
        out.append([float(v / m) for v in n])
    return np.array(out)


def readings(zone, qr):
    """The admission tests of the four readings for one contact's zone (doubles)."""
    a = scaled_normals([f["normal"] for f in zone["facets"]])
    lim = qr * np.linalg.norm(a, axis=1)
    zones = [np.array(z) for z in zone["primitive_zones"]]
    zone_j = list(zone["zone_primitive"])

    def inside(w, facets):  # (wrenches x facets) -> per wrench: in every half-space
        return np.all(w @ a[facets].T > lim[facets], axis=1)

    every = np.arange(len(a))
    return {
        "paper": lambda w: bool(np.any(inside(w, every))),
        "primitive": lambda w: all(np.any(inside(w, f)) for f in zones),
        "same-j": lambda w: any(j < len(w) and bool(inside(w[j:j + 1], f)[0]) for f, j in zip(zones, zone_j)),
        "union": lambda w: any(np.any(inside(w, f)) for f in zones),
    }


def check_grasps(obj, model, regions, qr, samples, rng):
    """Draws grasps (one point per region: uniform, plus the region's last-grown points) and
    decides them exactly; returns (drawn, failures) with failures as (contacts, status, Q)."""
    grasps = set()
    for _ in range(samples):
        grasps.add(tuple(rng.choice(r) for r in regions))
    for tail in (1, 2, 3):  # points at the far end of each region
        grasps.add(tuple(r[-min(tail, len(r))] for r in regions))
    grasps = [g for g in grasps if len(set(g)) == len(g)]
    batch = certgrasp.grasp_quality_batch(obj, np.array(grasps, dtype=np.int64), model, "filtered",
                                          exact_values=True)
    qr2 = Fraction(qr) ** 2
    failures = []
    for g, code, q2, q in zip(grasps, batch.status, batch.quality_squared, batch.quality):
        status = batch.status_names[code]
        if status != "interior" or Fraction(q2) < qr2:
            failures.append((list(g), status, float(q)))
    return len(grasps), failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("out_md")
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--cli", default=os.path.join(HERE, "..", "build", "certgrasp"))
    args = ap.parse_args()
    t0 = time.time()
    os.makedirs(args.work, exist_ok=True)
    if not os.path.exists(os.path.join(args.work, "workpiece.off")):
        subprocess.run([sys.executable, os.path.join(HERE, "make_objects.py"), args.work], check=True,
                       stdout=subprocess.DEVNULL)
    rng = random.Random(1)
    box = certgrasp.load_object(os.path.join(args.work, "parallelepiped.off"))
    part = certgrasp.load_object(os.path.join(args.work, "workpiece.off"))

    def start(obj, mu, seed):
        s = certgrasp.synthesize(obj, certgrasp.hard_finger(mu=mu, edges=8), 4, seed=seed, restarts=8)
        return [int(c) for c in s.grasps[0].contacts]

    hard, sfl = certgrasp.hard_finger, certgrasp.soft_finger_linear
    settings = []
    for seed in SEEDS:  # several starting grasps: synthesized as in reproduction.md, seeds 1, 2, 3
        gb, gp = start(box, "0.2", seed), start(part, "0.3", seed)
        settings += [
            (f"Fig. 3 nominal, start {seed}", "parallelepiped.off", box, gb, hard(mu="0.2", edges=8), "0.05"),
            (f"Fig. 3 mu 0.1, start {seed}", "parallelepiped.off", box, gb, hard(mu="0.1", edges=8), "0.05"),
            (f"Fig. 4 hard, start {seed}", "parallelepiped.off", box, gb, hard(mu="0.3", edges=8), "0.03"),
            (f"Fig. 4 SFL, start {seed}", "parallelepiped.off", box, gb, sfl(mu="0.3", mu_torsion="0.5", edges=8), "0.03"),
            (f"Fig. 8 nominal, start {seed}", "workpiece.off", part, gp, hard(mu="0.3", edges=8), "0.05"),
        ]
    rows, certs, examples = [], {}, []
    for name, mesh, obj, contacts, model, qr in settings:
        icr = certgrasp.independent_contact_regions(obj, contacts, model, qr=qr, arith="exact")
        if not icr.start.force_closure:
            rows.append((name, None))
            continue
        wr = point_wrenches(obj, model)
        sizes = {r: [] for r in ("paper", "primitive", "same-j", "union")}
        regions = {r: [] for r in sizes}
        cert_sizes = []
        for i, zone in enumerate(icr.nominal.zones):
            cert = emptiness_certificate([f["normal"] for f in zone["facets"]])
            cert_sizes.append(None if cert is None else len(cert))
            certs[f"{name}, contact {i}"] = {str(zone["facets"][k]["index"]): str(v) for k, v in (cert or {}).items()}
            tests = readings(zone, float(Fraction(qr)))
            for r, admits in tests.items():
                reg = grow(obj, contacts[i], wr, admits)
                regions[r].append(reg)
                sizes[r].append(len(reg))
        exact_sizes = [len(r) for r in icr.nominal.regions]
        if sizes["primitive"] != exact_sizes:
            print(f"{name}: the double growth of 'primitive' gives {sizes['primitive']}, the exact regions "
                  f"{exact_sizes}", file=sys.stderr)
        checks = {}
        for r in ("primitive", "same-j", "union"):
            if all(len(x) == 1 for x in regions[r]):
                checks[r] = (0, [])
                continue
            checks[r] = check_grasps(obj, model, regions[r], qr, args.samples, rng)
            for g, status, q in checks[r][1][:1]:
                examples.append((name, mesh, r, g, model, qr, status, q))
        rows.append((name, dict(contacts=contacts, qr=qr, sizes=sizes, exact_primitive=exact_sizes,
                                cert_sizes=cert_sizes, checks=checks, facets=[len(z["facets"]) for z in icr.nominal.zones])))

    # Each counterexample re-checked by the exact engine alone, through the command line.
    rechecked = []
    for name, mesh, r, g, model, qr, status, q in examples:
        cmd = [args.cli, "quality", "--mesh", os.path.join(args.work, mesh), "--contacts", ",".join(map(str, g)),
               "--model", model.type, "--mu", str(model.mu), "--edges", "8", "--arith", "exact", "--json", "-q"]
        if model.type == "sfl":
            cmd += ["--mu-torsion", str(model.mu_torsion)]
        j = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
        rechecked.append((name, r, g, qr, j["status"], j["quality"], j.get("quality_squared")))

    os.makedirs(os.path.join(HERE, "inclusion_rules"), exist_ok=True)
    with open(os.path.join(HERE, "inclusion_rules", "emptiness_certificates.json"), "w") as f:
        json.dump(certs, f, indent=1, sort_keys=True)
    write_md(args.out_md, rows, rechecked, args.samples, time.time() - t0)


def write_md(path, rows, rechecked, samples, seconds):
    L = []
    L.append("# The readings of Algorithm 1, step 4d\n")
    L.append("Generated by `papers/run_inclusion_rules.sh` (`papers/inclusion_rules.py`) in "
             f"{seconds:.0f} s; every number below is from that run.\n")
    L.append("""Step 4d of Algorithm 1 admits a neighbour `p_s` into region i "if there is a j such that
`w_sj` lies in the intersection of the half-spaces `H_k`", where a half-space `H_k = {x : a_k.x > Q_r
|a_k|}` is built for every facet `F_k` of `P = CH(W)` "having at least one vertex `w_ij`" (step 4a).
The sentence can be read four ways; `F(i)` is the set of facets through some primitive of contact
i and `S_ij` the intersection of the `H_k` over the facets through the primitive `w_ij`:

| reading | a neighbour joins region i when | status |
|---|---|---|
| `paper` | one of its wrenches lies in `S_i`, the intersection over all of `F(i)` (the sentence as printed) | proven: no point but the start ever joins (exact certificate below) |
| `primitive` | every `S_ij` holds one of its wrenches (certgrasp's default, `--rule primitive`) | certified: docs/design.md, proof P4.3 |
| `same-j` | for some j its j-th wrench lies in `S_ij` (the j of the point and of the zone the same) | not certified: counterexamples below |
| `union` | one of its wrenches lies in some `S_ij` | not certified: counterexamples below |

**Why `paper` is empty.** If rationals `mu_k >= 0` with `sum mu_k = 1` satisfy
`sum mu_k a_k = 0`, then for every x, `sum mu_k a_k.x = 0`; a point x of every `H_k` would have
`a_k.x > Q_r |a_k| > 0` for each k and so a positive sum. So the intersection `S_i` is empty in all
of R^6, for every `Q_r > 0`, and no wrench of any point can be in it. Such `mu` exists exactly when
0 is in the convex hull of the (unnormalised) facet normals of `F(i)`, which is what happens when
the facets of `F(i)` surround the start wrenches from all sides. The certificates were found on the
support of a double-precision LP (scipy's HiGHS) and then solved and checked in rationals: the
equalities hold exactly and every `mu_k` is a non-negative rational. They are in
`papers/inclusion_rules/emptiness_certificates.json` (facet index in the start hull -> `mu_k`).

**How the regions were grown.** `primitive` sizes are certgrasp's exact regions
(`independent_contact_regions(..., arith="exact")`). For the comparison all four readings were also
grown by the same breadth-first search in double precision (the zone data of the exact run, each
wrench of the certified generator rounded to double), as another implementation would: that is
the "grown" column; for `primitive` it must match the exact one (a check of this script).

**How the uncertified readings were tested.** """ + f"""For each setting, {samples} grasps were drawn with one
point per region, uniformly, plus the grasps of the last-grown points of every region, and decided
by certgrasp's batch call in filtered mode (the exact answers). A grasp fails when it is not force
closure or its exact `Q^2` is below `Q_r^2`. Each failure listed at the end was re-checked by the
exact engine alone (`certgrasp quality --arith exact`).
""")
    L.append("## Results\n")
    L.append("| setting | start contacts | Q_r | facets in F(i) | `paper`: certificate support (emptiness proven) | region sizes grown: paper / primitive / same-j / union | `primitive` exact regions | sampled grasps failing: primitive / same-j / union |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name, d in rows:
        if d is None:
            L.append(f"| {name} | | | | start grasp not force closure | | | |")
            continue
        cert = ", ".join("none found" if c is None else f"{c} facets" for c in d["cert_sizes"])
        sz = "; ".join(" / ".join(str(d["sizes"][r][i]) for r in ("paper", "primitive", "same-j", "union"))
                       for i in range(len(d["contacts"])))
        fails = " / ".join(f"{len(d['checks'][r][1])} of {d['checks'][r][0]}" for r in ("primitive", "same-j", "union"))
        L.append(f"| {name} | {','.join(map(str, d['contacts']))} | {d['qr']} | {', '.join(map(str, d['facets']))} | "
                 f"{cert} | {sz} | {', '.join(map(str, d['exact_primitive']))} | {fails} |")
    L.append("")
    L.append("Region sizes are listed per finger (finger 1; finger 2; ...). A region of size 1 is its start point. "
             "The starting grasps are synthesized as in `reproduction.md` (`certgrasp grasp`, hard finger, m = 8, "
             f"4 fingers, 8 restarts; mu 0.2 on the box, 0.3 on the workpiece) with seeds {', '.join(map(str, SEEDS))}.\n")
    total = {r: [0, 0] for r in ("primitive", "same-j", "union")}
    for _, d in rows:
        if d is None:
            continue
        for r in total:
            total[r][0] += len(d["checks"][r][1])
            total[r][1] += d["checks"][r][0]
    L.append("Over all settings and starts, the sampled grasps that fail (with a 95 % Clopper-Pearson interval "
             "for the failing fraction of such grasps):\n")
    L.append("| reading | failing / drawn | fraction | 95 % interval |")
    L.append("|---|---|---|---|")
    for r, (k, n) in total.items():
        lo, hi = clopper_pearson(k, n)
        frac = k / n if n else 0
        L.append(f"| `{r}` | {k} / {n} | {100 * frac:.2g} % | {100 * lo:.2g} % to {100 * hi:.2g} % |")
    L.append("")
    L.append("## Counterexamples, re-checked by the exact engine\n")
    if not rechecked:
        L.append("None were found.\n")
    else:
        L.append("| setting | reading | contacts | Q_r | exact status | Q | fails by |")
        L.append("|---|---|---|---|---|---|---|")
        for name, r, g, qr, status, q, q2 in rechecked:
            why = "not force closure" if status != "interior" else "Q below Q_r"
            assert status != "interior" or Fraction(q2) < Fraction(qr) ** 2  # the exact engine agrees
            L.append(f"| {name} | {r} | {','.join(map(str, g))} | {qr} | {status} | {q:.6g} | {why} |")
        L.append("")
        L.append("Each row is a grasp with every fingertip in its region of that reading; the exact engine "
                 "finds it not force closure or below the required quality, so that reading's regions do not "
                 "guarantee what an ICR promises.\n")
    with open(path, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
