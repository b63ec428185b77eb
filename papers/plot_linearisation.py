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
    objects = [r["object"] for r in grasps]
    markers = dict(zip(objects, "osD^v<>"))
    colours = {o: f"C{i}" for i, o in enumerate(objects)}
    md = []
    P = md.append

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
        mm = np.array([3, 64])
        ax.loglog(mm, 1.0 * (mm / 3.0) ** -2, "k:", lw=1, label="slope -2")
        ax.set_title(f"{model}: (Q_outer - Q_inner) / Q_outer")
        ax.set_xlabel("cone edges m")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{d}/gap_hard_sfl.png", dpi=80)
    plt.close(fig)

    # ---------- SFE
    sfits = {}
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for o in objects:
        for arith, style in (("float", "-"), ("exact", "none")):
            rs = [r for r in sfe if r["object"] == o and r["arith"] == arith
                  and r["status_inner"] == "interior" and r["status_outer"] == "interior"]
            a = sorted([r for r in rs if r["K"] == "2"], key=lambda r: int(r["m_or_J"]))
            b = sorted([r for r in rs if r["m_or_J"] == "16"], key=lambda r: int(r["K"]))
            for ax, sub, key in ((axes[0], a, "m_or_J"), (axes[1], b, "K")):
                if sub:
                    x = [int(r[key]) for r in sub]
                    y = [fnum(r["rel_gap"]) for r in sub]
                    ax.loglog(x, y, linestyle=style, marker=markers[o], color=colours[o], mfc="none" if arith == "float" else None,
                              ms=4 if arith == "float" else 6, label=f"{o} ({arith})")
                    if arith == "float":
                        sel = [(p, q) for p, q in zip(x, y) if (p >= 6 if key == "m_or_J" else True)]
                        sfits[(o, key)] = slope([p for p, _ in sel], [q for _, q in sel])
    axes[0].set_title("SFE, K = 2: gap vs J")
    axes[0].set_xlabel("J")
    axes[1].set_title("SFE, J = 16: gap vs K")
    axes[1].set_xlabel("K")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{d}/gap_sfe.png", dpi=80)
    plt.close(fig)

    # ---------- disagreement
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for o in objects:
        for model, style in (("hard", "-"), ("sfl", "--")):
            rs = [r for r in dis if r["object"] == o and r["model"] == model]
            m = [int(r["m"]) for r in rs]
            y = [int(r["undecided"]) / max(1, int(r["samples"]) - int(r["float_failures"])) for r in rs]
            ax.plot(m, y, linestyle=style, marker=markers[o], color=colours[o], ms=4, label=f"{o} {model}")
    ax.set_xscale("log")
    ax.set_xlabel("cone edges m")
    ax.set_ylabel("fraction of random grasps undecided")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{d}/disagreement.png", dpi=80)
    plt.close(fig)

    # ---------- ICR sizes
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for o in objects:
        for lin, style in (("inner", "-"), ("outer", "--")):
            rs = [r for r in icr if r["object"] == o and r["linearisation"] == lin and r["arith"] == "float"
                  and r["status"] == "ok"]
            m = [int(r["m"]) for r in rs]
            axes[0].plot(m, [int(r["faces_total"]) for r in rs], linestyle=style, marker=markers[o], color=colours[o], ms=4,
                         label=f"{o} {lin}")
            axes[1].plot(m, [fnum(r["area_total"]) for r in rs], linestyle=style, marker=markers[o], color=colours[o], ms=4,
                         label=f"{o} {lin}")
    axes[0].set_ylabel("faces in the 4 regions")
    axes[1].set_ylabel("area of the 4 regions (mesh units^2)")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cone edges m")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{d}/icr_sizes.png", dpi=80)
    plt.close(fig)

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

    ms = sorted({int(r["m"]) for r in dis})
    t = ["| object | model | " + " | ".join(f"m={m}" for m in ms) + " |", "|---|---|" + "---|" * len(ms)]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in ms:
                r = [x for x in dis if x["object"] == o and x["model"] == model and int(x["m"]) == m]
                if not r:
                    cells.append("-")
                    continue
                r = r[0]
                n = int(r["samples"]) - int(r["float_failures"])
                c = f"{int(r['undecided'])}/{n}"
                if int(r["undecided_exact_checked"]):
                    c += f" (exact {r['undecided_exact_confirmed']}/{r['undecided_exact_checked']})"
                cells.append(c)
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    tables["DISAGREE"] = "\n".join(t)
    t = ["| object | model | " + " | ".join(f"m={m}" for m in ms) + " |", "|---|---|" + "---|" * len(ms)]
    for o in objects:
        for model in ("hard", "sfl"):
            cells = []
            for m in ms:
                r = [x for x in dis if x["object"] == o and x["model"] == model and int(x["m"]) == m]
                cells.append(f"{r[0]['fc_inner']}/{r[0]['fc_outer']}" if r else "-")
            t.append(f"| {o} | {model} | " + " | ".join(cells) + " |")
    tables["FC_COUNTS"] = "\n".join(t)
    samples = {r["samples"] for r in dis}
    tables["SAMPLES"] = ", ".join(sorted(samples))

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
    diag = []
    for r in sfe:
        if r["object"] == objects[0] and r["arith"] == "float" and int(r["m_or_J"]) == 4 * int(r["K"]) \
                and r["status_inner"] == "interior" and r["status_outer"] == "interior":
            diag.append((int(r["m_or_J"]), fnum(r["rel_gap"])))
    diag.sort()
    tables["SFE_DIAG"] = (f"{objects[0]}, J = 4K, points " + ", ".join(f"(J={j}: {g(y, 3)})" for j, y in diag) +
                          f": slope in J {g(slope([j for j, _ in diag], [y for _, y in diag]), 3)}") if len(diag) >= 2 else "-"
    tables["SFE_K_SLOPE_RANGE"] = f"{g(min(ks), 3)} to {g(max(ks), 3)}" if ks else "-"

    def frac(m):
        rs = [r for r in dis if int(r["m"]) == m]
        und = sum(int(r["undecided"]) for r in rs)
        n = sum(int(r["samples"]) - int(r["float_failures"]) for r in rs)
        return f"{und} of {n}" if n else "-"

    tables["UND_FIRST"] = f"m = {ms[0]}: {frac(ms[0])}" if ms else "-"
    tables["UND_LAST"] = f"m = {ms[-1]}: {frac(ms[-1])}" if ms else "-"
    conf = sum(int(r["undecided_exact_confirmed"]) for r in dis)
    chk = sum(int(r["undecided_exact_checked"]) for r in dis)
    tables["UND_EXACT"] = f"{conf} of {chk}"
    if conf == chk:
        tables["UND_EXACT_SENTENCE"] = (f"Every undecided grasp that was re-checked exactly ({chk}) is undecided in exact "
                                        "arithmetic too, so these are disagreements of the two linearisations, not float noise.")
    else:
        tables["UND_EXACT_SENTENCE"] = (f"Of the {chk} undecided grasps re-checked exactly, {conf} are undecided in exact "
                                        f"arithmetic too; the other {chk - conf} are float artefacts (in exact arithmetic "
                                        "inner and outer agree; the float status of a grasp with the origin very near a "
                                        "facet is not reliable), so the float counts slightly overstate the disagreement.")
    ratios = {}
    for k in keys:
        ri = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "inner" and r["status"] == "ok"]
        ro = [r for r in icr if (r["object"], r["m"], r["arith"]) == k and r["linearisation"] == "outer" and r["status"] == "ok"]
        if ri and ro and fnum(ri[0]["area_total"]) > 0 and k[2] == "float":
            ratios.setdefault(int(k[1]), []).append(fnum(ro[0]["area_total"]) / fnum(ri[0]["area_total"]))
    tables["ICR_RATIOS"] = "; ".join(f"m = {m}: {g(min(v), 3)} to {g(max(v), 3)}" for m, v in sorted(ratios.items()))

    for k, v in tables.items():
        text = text.replace("{{" + k + "}}", v)
    text = text.replace("{{DIR}}", rel)
    with open(out_md, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
