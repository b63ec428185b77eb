#!/usr/bin/python3
"""Plots and the Markdown write-up of the linearisation study from the CSV files written by
papers/linearisation/linearisation.cpp (run by papers/run_linearisation.sh).

  /usr/bin/python3 papers/plot_linearisation.py CSV_DIR OUT.md

Every number in OUT.md is read from the CSV files here.
"""
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from binomial import clopper_pearson  # noqa: E402
from figure_files import save  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fnum(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def g(x, digits=4):
    if isinstance(x, str):
        return x
    if x != x:
        return "-"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def slope(xs, ys):
    xs, ys = np.array(xs, float), np.array(ys, float)
    ok = (xs > 0) & (ys > 0) & np.isfinite(ys)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(xs[ok]), np.log(ys[ok]), 1)[0])


def main():
    d, out_md = sys.argv[1], sys.argv[2]
    rel = os.path.relpath(d, os.path.dirname(os.path.abspath(out_md)))
    grasps = rows(f"{d}/grasps.csv")
    gap = rows(f"{d}/gap_hard_sfl.csv")
    sfe = rows(f"{d}/gap_sfe.csv")
    dis = rows(f"{d}/disagreement.csv")
    icr = rows(f"{d}/icr_sizes.csv")
    timing = rows(f"{d}/timing.csv")
    objects = [r["object"] for r in grasps]
    markers = dict(zip(objects, "osD^v<>"))
    colours = {o: f"C{i}" for i, o in enumerate(objects)}

    # ---------- gap vs m, hard and SFL
    fits = {}
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for ax, model in zip(axes, ("hard", "sfl")):
        for o in objects:
            for arith, style in (("float", "-"), ("exact", "none")):
                rs = [r for r in gap if r["object"] == o and r["model"] == model and r["arith"] == arith
                      and r["status_inner"] == "interior" and r["status_outer"] == "interior"]
                m = [int(r["m_or_J"]) for r in rs]
                y = [fnum(r["rel_gap"]) for r in rs]
                if not m:
                    continue
                ax.loglog(m, y, linestyle=style, marker=markers[o], color=colours[o], mfc="none" if arith == "float" else None,
                          ms=4 if arith == "float" else 6, label=f"{o} ({arith})")
                if arith == "float":
                    sel = [(a, b) for a, b in zip(m, y) if a >= 8]
                    fits[(o, model)] = slope([a for a, _ in sel], [b for _, b in sel])
        mm = np.geomspace(3, 64, 60)
        ax.loglog(mm, 1 - np.cos(np.pi / mm), "k-", lw=1.5, alpha=0.6, label="1 - cos(pi/m)")
        ax.set_title(f"{'hard finger' if model == 'hard' else 'SFL'}, mu = 0.5")
        ax.set_xlabel("cone edges m")
        ax.set_xticks([3, 4, 6, 8, 12, 16, 24, 32, 48, 64])
        ax.set_xticklabels(["3", "4", "6", "8", "12", "16", "24", "32", "48", "64"])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("relative gap (Q_outer - Q_inner) / Q_outer")
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save(fig, f"{d}/gap_hard_sfl")

    # ---------- SFE
    sfits = {}
    diag_fits = {}
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
    for o in objects:
        for arith, style in (("float", "-"), ("exact", "none")):
            rs = [r for r in sfe if r["object"] == o and r["arith"] == arith
                  and r["status_inner"] == "interior" and r["status_outer"] == "interior"]
            a = sorted([r for r in rs if r["K"] == "2"], key=lambda r: int(r["m_or_J"]))
            b = sorted([r for r in rs if r["m_or_J"] == "16"], key=lambda r: int(r["K"]))
            c = sorted([r for r in rs if int(r["m_or_J"]) == 4 * int(r["K"])], key=lambda r: int(r["K"]))
            for ax, sub, key in ((axes[0], a, "m_or_J"), (axes[1], b, "K"), (axes[2], c, "primitives_per_contact")):
                if sub:
                    x = [int(r[key]) for r in sub]
                    y = [fnum(r["rel_gap"]) for r in sub]
                    ax.loglog(x, y, linestyle=style, marker=markers[o], color=colours[o], mfc="none" if arith == "float" else None,
                              ms=4 if arith == "float" else 6, label=f"{o} ({arith})")
                    if arith == "float":
                        if key == "primitives_per_contact":
                            diag_fits[o] = (slope([int(r["m_or_J"]) for r in sub], y), [(int(r["m_or_J"]), q) for r, q in zip(sub, y)])
                        else:
                            sel = [(p, q) for p, q in zip(x, y) if (p >= 6 if key == "m_or_J" else True)]
                            sfits[(o, key)] = slope([p for p, _ in sel], [q for _, q in sel])
    axes[0].set_xticks([3, 4, 6, 8, 12, 16, 24, 32])
    axes[0].set_xticklabels(["3", "4", "6", "8", "12", "16", "24", "32"])
    axes[1].set_xticks([1, 2, 3, 4, 6, 8])
    axes[1].set_xticklabels(["1", "2", "3", "4", "6", "8"])
    axes[0].set_title("SFE, K = 2 latitudes: gap vs J")
    axes[0].set_xlabel("points per latitude J")
    axes[1].set_title("SFE, J = 16: gap vs K")
    axes[1].set_xlabel("latitudes per hemisphere K")
    axes[2].set_title("SFE, J = 4K: gap vs primitives")
    axes[2].set_xlabel("primitives per contact (2K - 1) J + 2")
    axes[0].set_ylabel("relative gap (Q_outer - Q_inner) / Q_outer")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save(fig, f"{d}/gap_sfe")

    # ---------- disagreement (certified statuses): undecided among outer force-closure grasps
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    for ax, model in zip(axes, ("hard", "sfl")):
        for j, o in enumerate(objects):
            rs = [r for r in dis if r["object"] == o and r["model"] == model]
            m = np.array([int(r["m"]) for r in rs], float) * (1 + 0.025 * (j - 2))
            k = [int(r["undecided"]) for r in rs]
            n = [int(r["fc_outer"]) for r in rs]
            y = np.array([a / b if b else np.nan for a, b in zip(k, n)])
            ci = np.array([clopper_pearson(a, b) for a, b in zip(k, n)])
            ax.errorbar(m, y, yerr=[y - ci[:, 0], ci[:, 1] - y], marker=markers[o], color=colours[o], ms=4,
                        capsize=2, lw=1, label=o)
        ax.set_xscale("log")
        ax.set_xticks([3, 4, 5, 6, 8, 10, 12, 16])
        ax.set_xticklabels(["3", "4", "5", "6", "8", "10", "12", "16"])
        ax.set_xlabel("cone edges m")
        ax.set_title(f"{'hard finger' if model == 'hard' else 'SFL'}: undecided / outer force closure")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("fraction undecided (95 % interval)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, f"{d}/disagreement")

    # ---------- runtime against accuracy (hard finger)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {"exact": ("s", "--"), "filtered": ("o", "-"), "float": ("^", ":")}
    for o in objects:
        for arith, (mk, ls) in styles.items():
            rs = sorted([r for r in timing if r["object"] == o and r["arith"] == arith], key=lambda r: int(r["m"]))
            if rs:
                ax.loglog([fnum(r["seconds_mean"]) for r in rs], [fnum(r["rel_gap_mean"]) for r in rs], linestyle=ls,
                          marker=mk, color=colours[o], ms=4, lw=1, label=f"{o} {arith}")
    first = [r for r in timing if r["object"] == objects[0] and r["arith"] == "filtered"]
    for r in first:
        ax.annotate(f"m={r['m']}", (fnum(r["seconds_mean"]), fnum(r["rel_gap_mean"])), fontsize=6,
                    textcoords="offset points", xytext=(3, 3))
    ax.set_xlabel("seconds per grasp (inner and outer hull, mean)")
    ax.set_ylabel("relative gap (mean over the grasps)")
    ax.set_title("hard finger: accuracy against runtime per m")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=5, ncol=3)
    fig.tight_layout()
    save(fig, f"{d}/timing")

    # ---------- ICR sizes, relative to the finest inner regions (m = 64), linear axes
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    mticks = sorted({int(r["m"]) for r in icr})
    for o in objects:
        ref = [r for r in icr if r["object"] == o and r["linearisation"] == "inner" and r["arith"] == "float"
               and r["status"] == "ok" and int(r["m"]) == max(mticks)]
        if not ref or int(ref[0]["faces_total"]) == 0:
            continue
        f0, a0 = int(ref[0]["faces_total"]), fnum(ref[0]["area_total"])
        for lin, style in (("inner", "-"), ("outer", "--")):
            rs = [r for r in icr if r["object"] == o and r["linearisation"] == lin and r["arith"] == "float"
                  and r["status"] == "ok"]
            m = [int(r["m"]) for r in rs]
            axes[0].plot(m, [int(r["faces_total"]) / f0 for r in rs], linestyle=style, marker=markers[o],
                         color=colours[o], ms=4, label=f"{o} {lin}")
            axes[1].plot(m, [fnum(r["area_total"]) / a0 for r in rs], linestyle=style, marker=markers[o],
                         color=colours[o], ms=4, label=f"{o} {lin}")
    axes[0].set_ylabel(f"size / size of the inner regions at m = {max(mticks)}")
    axes[0].set_title("faces in the 4 regions")
    axes[1].set_title("area of the 4 regions")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xticks(mticks)
        ax.set_xticklabels([str(x) for x in mticks])
        ax.set_xlabel("cone edges m (hard finger)")
        ax.axhline(1, color="k", lw=0.8, alpha=0.5)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save(fig, f"{d}/icr_sizes")

    # ---------- Markdown
    text = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "linearisation_text.md")).read()
    tables = {}

    t = ["| object | kind | faces | rho | mu | mu_l = mu_e | grasp (face indices) |", "|---|---|---|---|---|---|---|"]
    for r in grasps:
        t.append(f"| {r['object']} | {r['kind']} | {r['faces']} | {g(fnum(r['rho']), 6)} | {r['mu']} | "
                 f"{g(fnum(r['mu_torsion']), 6)} | {r['contacts']} |")
    tables["GRASPS"] = "\n".join(t)

    def gap_table(data, model, keyname):
        t = [f"| object | {keyname} | prims/contact | arith | Q_inner | Q_outer | rel. gap | facets in/out | time in/out (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
        for r in data:
            if model and r["model"] != model:
                continue
            qi, qo = fnum(r["q_inner"]), fnum(r["q_outer"])
            st = "" if r["status_inner"] == "interior" else f" ({r['status_inner']})"
            k = r["m_or_J"] if keyname == "m" else f"{r['m_or_J']}, {r['K']}"
            ar = r["arith"] + (f" (joggled {g(fnum(r['joggle']), 1)})" if fnum(r.get("joggle", "0")) > 0 else "")
            t.append(f"| {r['object']} | {k} | {r['primitives_per_contact']} | {ar} | {g(qi, 6)}{st} | "
                     f"{g(qo, 6)} | {g(fnum(r['rel_gap']), 3)} | {r['facets_inner']}/{r['facets_outer']} | "
                     f"{g(fnum(r['seconds_inner']), 2)}/{g(fnum(r['seconds_outer']), 2)} |")
        return "\n".join(t)

    def pick(data, o, model, m, K=None):
        c = [r for r in data if r["object"] == o and (model is None or r["model"] == model) and int(r["m_or_J"]) == m
             and (K is None or int(r["K"]) == K) and r["status_inner"] == "interior" and r["status_outer"] == "interior"]
        c.sort(key=lambda r: r["arith"] != "exact")
        return c[0] if c else None

    sm = [3, 4, 6, 8, 12, 16, 24, 32, 48, 64]
    t = ["| object | model | " + " | ".join(f"m={m}" for m in sm) + " |", "|---|---|" + "---|" * len(sm)]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in sm:
                r = pick(gap, o, model, m)
                cells.append("-" if r is None else g(fnum(r["rel_gap"]), 3) + ("" if r["arith"] == "exact" else "f"))
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    t.append("| reference | 1 - cos(pi/m) | " + " | ".join(g(1 - math.cos(math.pi / m), 3) for m in sm) + " |")
    tables["GAP_SUMMARY"] = "\n".join(t)
    t = ["| object | model | " + " | ".join(f"m={m}" for m in (4, 8, 16, 64)) + " |", "|---|---|---|---|---|---|"]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in (4, 8, 16, 64):
                r = pick(gap, o, model, m)
                cells.append("-" if r is None else f"{g(fnum(r['q_inner']), 5)} / {g(fnum(r['q_outer']), 5)}")
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    tables["Q_SUMMARY"] = "\n".join(t)
    sj = [3, 4, 6, 8, 12, 16, 24, 32]
    t = ["| object | K | " + " | ".join(f"J={j}" for j in sj) + " |", "|---|---|" + "---|" * len(sj)]
    for o in objects:
        for K in (1, 2, 3, 4, 6, 8):
            cells = []
            for j in sj:
                r = pick(sfe, o, None, j, K)
                cells.append("-" if r is None else g(fnum(r["rel_gap"]), 3) + ("" if r["arith"] == "exact" else "f"))
            if any(c != "-" for c in cells):
                t.append(f"| {o} | {K} | " + " | ".join(cells) + " |")
    tables["SFE_SUMMARY"] = "\n".join(t)

    tables["GAP_HARD"] = gap_table(gap, "hard", "m")
    tables["GAP_SFL"] = gap_table(gap, "sfl", "m")
    tables["GAP_SFE"] = gap_table(sfe, None, "J, K")

    t = ["| object | hard: slope of gap vs m (m >= 8) | SFL: slope (m >= 8) | SFE: slope vs J (K = 2, J >= 6) | SFE: slope vs K (J = 16) |",
         "|---|---|---|---|---|"]
    for o in objects:
        t.append(f"| {o} | {g(fits.get((o, 'hard'), float('nan')), 3)} | {g(fits.get((o, 'sfl'), float('nan')), 3)} | "
                 f"{g(sfits.get((o, 'm_or_J'), float('nan')), 3)} | {g(sfits.get((o, 'K'), float('nan')), 3)} |")
    tables["SLOPES"] = "\n".join(t)

    def pct(k, n):
        if n == 0:
            return "-"
        lo, hi = clopper_pearson(k, n)
        return f"{k}/{n} = {100 * k / n:.1f} % ({100 * lo:.1f}-{100 * hi:.1f})"

    ms = sorted({int(r["m"]) for r in dis})
    disr = {(r["object"], r["model"], int(r["m"])): r for r in dis}
    t = ["| object | model | " + " | ".join(f"m={m}" for m in ms) + " |", "|---|---|" + "---|" * len(ms)]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in ms:
                r = disr.get((o, model, m))
                cells.append("-" if r is None else pct(int(r["undecided"]), int(r["fc_outer"])))
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    tables["DISAGREE"] = "\n".join(t)
    t = ["| object | model | " + " | ".join(f"m={m}" for m in ms) + " |", "|---|---|" + "---|" * len(ms)]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in ms:
                r = disr.get((o, model, m))
                cells.append(f"{r['fc_inner']}/{r['fc_outer']}/{r['undecided']}" if r else "-")
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    tables["FC_COUNTS"] = "\n".join(t)
    samples = {r["samples"] for r in dis}
    tables["SAMPLES"] = ", ".join(sorted(samples))

    def pooled(m, model=None):
        rs = [r for r in dis if int(r["m"]) == m and (model is None or r["model"] == model)]
        return sum(int(r["undecided"]) for r in rs), sum(int(r["fc_outer"]) for r in rs), \
            sum(int(r["samples"]) for r in rs)

    t = ["| m | undecided / outer force closure, hard (95 % interval) | the same, SFL | undecided / all grasps, both models |",
         "|---|---|---|---|"]
    for m in ms:
        kh, nh, _ = pooled(m, "hard")
        ks, ns, _ = pooled(m, "sfl")
        k, _, n = pooled(m)
        t.append(f"| {m} | {pct(kh, nh)} | {pct(ks, ns)} | {pct(k, n)} |")
    tables["DISAGREE_POOLED"] = "\n".join(t)
    fw = sum(int(r["float_wrong_inner"]) + int(r["float_wrong_outer"]) for r in dis)
    ff = sum(int(r["float_failures"]) for r in dis)
    fn = sum(2 * int(r["samples"]) for r in dis)
    tables["FLOAT_WRONG"] = (f"{fw} of {fn} float statuses (inner and outer, all rows) differ from the certified ones, "
                             f"and qhull failed on {ff} of {fn // 2} float sandwiches")
    tsec = sum(fnum(r["seconds_filtered"]) for r in dis)
    fsec = sum(fnum(r["seconds_float"]) for r in dis)
    tables["DIS_TIME"] = f"{g(tsec, 3)} s certified (filtered), {g(fsec, 3)} s float"

    # 1 - cos(pi/m) against the measured gap (hard and SFL, m >= 8, the value used in the summary)
    t = ["| object | model | gap / (1 - cos(pi/m)) at m = 8, 12, 16, 24, 32, 48, 64 | min | max |", "|---|---|---|---|---|"]
    allr = []
    for o in objects:
        for model in ("hard", "sfl"):
            vals = []
            for m in (8, 12, 16, 24, 32, 48, 64):
                r = pick(gap, o, model, m)
                if r is not None:
                    vals.append(fnum(r["rel_gap"]) / (1 - math.cos(math.pi / m)))
            allr += vals
            if vals:
                t.append(f"| {o} | {model} | {' '.join(g(v, 3) for v in vals)} | {g(min(vals), 3)} | {g(max(vals), 3)} |")
    tables["COS_RATIO"] = "\n".join(t)
    tables["COS_RATIO_RANGE"] = f"{g(min(allr), 3)} to {g(max(allr), 3)}" if allr else "-"

    # SFE diagonal J = 4K on every object
    t = ["| object | J = 4, K = 1 | J = 8, K = 2 | J = 12, K = 3 | J = 16, K = 4 | slope in J |", "|---|---|---|---|---|---|"]
    for o in objects:
        if o in diag_fits:
            sl, pts = diag_fits[o]
            cells = {j: y for j, y in pts}
            t.append(f"| {o} | " + " | ".join(g(cells.get(j, float('nan')), 3) for j in (4, 8, 12, 16)) + f" | {g(sl, 3)} |")
    tables["SFE_DIAG_TABLE"] = "\n".join(t)
    dsl = [v[0] for v in diag_fits.values() if v[0] == v[0]]
    tables["SFE_DIAG_RANGE"] = f"{g(min(dsl), 3)} to {g(max(dsl), 3)}" if dsl else "-"

    t = ["| object | Pareto front (J, K: primitives per contact, gap) |", "|---|---|"]
    for o in objects:
        pts = [(int(r["primitives_per_contact"]), fnum(r["rel_gap"]), int(r["m_or_J"]), int(r["K"])) for r in sfe
               if r["object"] == o and r["arith"] == "float" and r["status_inner"] == "interior"
               and r["status_outer"] == "interior"]
        front = [p for p in pts if not any(q[0] <= p[0] and q[1] < p[1] for q in pts)]
        front.sort()
        t.append(f"| {o} | " + ", ".join(f"({j}, {k}: {n}, {g(y, 2)})" for n, y, j, k in front) + " |")
    tables["SFE_PARETO"] = "\n".join(t)
    tables["SFE_EXACT_MAX"] = str(max((int(r["primitives_per_contact"]) for r in sfe if r["arith"] == "exact"), default=0))
    tables["EXACT_MAX"] = str(max((int(r["m"]) for r in timing if r["arith"] == "exact"), default=0))
    secs = os.path.join(d, "run_seconds")
    tables["RUN_SECONDS"] = open(secs).read().strip() if os.path.exists(secs) else "-"

    # runtime against accuracy
    tms = sorted({int(r["m"]) for r in timing})
    t = ["| object | arith | " + " | ".join(f"m={m}" for m in tms) + " |", "|---|---|" + "---|" * len(tms)]
    tr = {(r["object"], r["arith"], int(r["m"])): r for r in timing}
    for o in objects:
        for arith in ("exact", "filtered", "float"):
            cells = []
            for m in tms:
                r = tr.get((o, arith, int(m)))
                cells.append("-" if r is None else f"{g(fnum(r['seconds_mean']), 2)} s")
            t.append(f"| {o} | {arith} | " + " | ".join(cells) + " |")
        cells = []
        for m in tms:
            r = tr.get((o, "filtered", int(m)))
            cells.append("-" if r is None else f"{g(fnum(r['rel_gap_mean']), 3)} ({g(fnum(r['rel_gap_min']), 2)}-{g(fnum(r['rel_gap_max']), 2)})")
        t.append(f"| {o} | gap: mean (min-max) | " + " | ".join(cells) + " |")
    tables["TIMING"] = "\n".join(t)
    tg = {r["grasps"] for r in timing if r["arith"] == "filtered"}
    tables["TIMING_GRASPS"] = ", ".join(sorted(tg))
    bad = [(r["object"], r["m"], r["arith"], r["agree"], r["grasps"]) for r in timing
           if r["arith"] != "filtered" and r["agree"] != r["grasps"]]
    tables["TIMING_AGREE"] = ("every exact and float row agrees with the filtered one (status, and Q to 1e-12)" if not bad else
                              "disagreements with the filtered answers: " + "; ".join(f"{o} m={m} {a}: {k} of {n} agree" for o, m, a, k, n in bad))
    ratios_t = []
    for o in objects:
        for m in tms:
            e, f, fl = tr.get((o, "exact", m)), tr.get((o, "filtered", m)), tr.get((o, "float", m))
            if f and fl and fnum(fl["seconds_mean"]) > 0:
                ratios_t.append((o, m, fnum(f["seconds_mean"]) / fnum(fl["seconds_mean"]),
                                 fnum(e["seconds_mean"]) / fnum(f["seconds_mean"]) if e and fnum(f["seconds_mean"]) > 0 else float("nan")))
    fr = [x[2] for x in ratios_t]
    er = [x[3] for x in ratios_t if x[3] == x[3]]
    worst_f = max(ratios_t, key=lambda x: x[2]) if ratios_t else None
    tables["TIMING_RATIOS"] = (f"filtered over float {g(min(fr), 3)} to {g(max(fr), 3)} (median {g(float(np.median(fr)), 3)}; "
                               f"the largest on the {worst_f[0]}, at m = {worst_f[1]}); "
                               f"exact over filtered {g(min(er), 3)} to {g(max(er), 3)} (median {g(float(np.median(er)), 3)})") if fr and er else "-"

    t = ["| object | m | Q_r | arith | inner: faces (per region) | inner: area | outer: faces (per region) | outer: area | outer/inner area | time in/out (s) |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    keys = []
    for r in icr:
        k = (r["object"], r["m"], r["arith"])
        if k not in keys:
            keys.append(k)
    for k in keys:
        ri = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "inner"]
        ro = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "outer"]
        if not ri or not ro:
            continue
        ri, ro = ri[0], ro[0]

        def cell(r):
            if r["status"] != "ok":
                return r["status"], "-"
            return f"{r['faces_total']} ({r['faces_per_region']})", g(fnum(r["area_total"]), 4)

        fi, ai = cell(ri)
        fo, ao = cell(ro)
        ratio = fnum(ro["area_total"]) / fnum(ri["area_total"]) if ri["status"] == ro["status"] == "ok" and fnum(ri["area_total"]) > 0 else float("nan")
        t.append(f"| {k[0]} | {k[1]} | {g(fnum(ri['q_r']), 4)} | {k[2]} | {fi} | {ai} | {fo} | {ao} | {g(ratio, 4)} | "
                 f"{g(fnum(ri['seconds']), 2)}/{g(fnum(ro['seconds']), 2)} |")
    tables["ICR"] = "\n".join(t)

    # exact vs float agreement
    worst, npairs = 0.0, 0
    for data in (gap, sfe):
        ex = {(r["object"], r["model"], r["m_or_J"], r["K"]): r for r in data if r["arith"] == "exact"}
        for r in data:
            k = (r["object"], r["model"], r["m_or_J"], r["K"])
            if r["arith"] == "float" and k in ex and fnum(r.get("joggle", "0")) == 0:
                for c in ("q_inner", "q_outer"):
                    a, b = fnum(r[c]), fnum(ex[k][c])
                    if b > 0:
                        worst = max(worst, abs(a - b) / b)
                        npairs += 1
    tables["EXACT_FLOAT_AGREE"] = f"the largest relative difference over {npairs} pairs is {g(worst, 2)}"
    same, diff = 0, 0
    exr = {(r["object"], r["m"], r["linearisation"]): r for r in icr if r["arith"] == "exact"}
    for r in icr:
        k = (r["object"], r["m"], r["linearisation"])
        if r["arith"] == "float" and k in exr:
            if r["faces_per_region"] == exr[k]["faces_per_region"]:
                same += 1
            else:
                diff += 1
    tables["ICR_AGREE"] = f"{same} of {same + diff} exact/float pairs have identical region sizes"

    # summary numbers quoted in the prose
    hs = [v for (o, mdl), v in fits.items() if v == v]
    tables["SLOPE_RANGE"] = f"{g(min(hs), 3)} to {g(max(hs), 3)}" if hs else "-"
    js = [v for (o, k), v in sfits.items() if k == "m_or_J" and v == v]
    ks = [v for (o, k), v in sfits.items() if k == "K" and v == v]
    tables["SFE_J_SLOPE_RANGE"] = f"{g(min(js), 3)} to {g(max(js), 3)}" if js else "-"
    tables["SFE_K_SLOPE_RANGE"] = f"{g(min(ks), 3)} to {g(max(ks), 3)}" if ks else "-"

    ratios = {}
    for k in keys:
        ri = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "inner" and r["status"] == "ok"]
        ro = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "outer" and r["status"] == "ok"]
        if ri and ro and fnum(ri[0]["area_total"]) > 0 and k[2] == "float":
            ratios.setdefault(int(k[1]), []).append(fnum(ro[0]["area_total"]) / fnum(ri[0]["area_total"]))
    per_obj = {}
    for k in keys:
        ri = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "inner" and r["status"] == "ok"]
        ro = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "outer" and r["status"] == "ok"]
        if ri and ro and fnum(ri[0]["area_total"]) > 0 and k[2] == "float":
            per_obj.setdefault(k[0], []).append((int(k[1]), fnum(ro[0]["area_total"]) / fnum(ri[0]["area_total"])))
    rises = []
    for o, v in per_obj.items():
        v.sort()
        rises += [f"{o} from m = {a[0]} to {b[0]}" for a, b in zip(v, v[1:]) if b[1] > a[1] + 1e-12]
    tables["ICR_NONMONO"] = ("The ratio rises with m in places (" + "; ".join(rises) + "), for the same reason as "
                             "Q_inner: the m-gons are not nested.") if rises else \
        "The ratio falls with m on every object here, although nothing forces it to (the m-gons are not nested)."
    tables["ICR_RATIOS"] = "; ".join(f"m = {m}: {g(min(v), 3)} to {g(max(v), 3)}" for m, v in sorted(ratios.items()))

    for k, v in tables.items():
        text = text.replace("{{" + k + "}}", v)
    text = text.replace("{{DIR}}", rel)
    with open(out_md, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
