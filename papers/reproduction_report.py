#!/usr/bin/python3
"""Tables, pictures and papers/reproduction.md from the RESULT.json files of
papers/run_reproduction.sh.

  /usr/bin/python3 papers/reproduction_report.py WORK_DIR OUT_DIR OUT.md CERTGRASP

Pictures: `CERTGRASP render` when the CLI has it, otherwise papers/render_regions.py.
Every number in OUT.md is computed here from the JSON files.
"""
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from render_regions import read_off  # noqa: E402


def load(work, name):
    with open(os.path.join(work, name)) as f:
        return json.load(f)


def areas(mesh):
    V, F = read_off(mesh)
    t = V[F]
    return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)


def g(x, d=4):
    return f"{x:.{d}g}"


class Renderer:
    def __init__(self, cg):
        self.cg = cg
        try:
            ok = subprocess.run([cg, "render", "--help"], capture_output=True).returncode == 0
        except OSError:
            ok = False
        self.native = ok
        self.name = "`certgrasp render`" if ok else "papers/render_regions.py (matplotlib)"
        self.group_views = {}

    def __call__(self, mesh, result, which, png, title, outline=None, outline_label=None, group=None):
        """PNG at `png` and a PDF beside it; `outline`: a second result whose certified regions are
        drawn as outlines (certgrasp render --outline). Pictures of one `group` (one figure,
        compared side by side) share the views chosen for the first of them."""
        import re
        if self.native:
            regions = {"regions": "certified", "nominal_regions": "nominal", "maximal_regions": "maximal"}[which]
            extra = ["--outline", outline, "--outline-label", outline_label] if outline else []
            views = self.group_views.get(group)
            if views:
                extra += ["--elev", f"{views[0][0]:g}", "--azim", f"{views[0][1]:g}", "--views", str(len(views))]
            ok = True
            for flag, path in (("--png", png), ("--pdf", os.path.splitext(png)[0] + ".pdf")):
                r = subprocess.run([self.cg, "render", result, flag, path, "--mesh", mesh, "--regions", regions,
                                    "--title", title, *extra], capture_output=True, text=True)
                ok = ok and r.returncode == 0
                if ok and group is not None and group not in self.group_views:
                    seen = [(float(e), float(a)) for e, a in re.findall(r"view --elev (\S+) --azim ([^,)\s]+)", r.stderr)]
                    self.group_views[group] = seen
                    extra += ["--elev", f"{seen[0][0]:g}", "--azim", f"{seen[0][1]:g}", "--views", str(len(seen))]
            if ok:
                return
            sys.stderr.write(f"certgrasp render failed ({r.stderr.strip()}); using render_regions.py\n")
            self.native = False
            self.name = "papers/render_regions.py (matplotlib; `certgrasp render` failed)"
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "render_regions.py"), mesh, result, png,
                        "--set", which, "--title", title], check=True)


def paper_rule_diagnosis(cg, work, mesh, result_name, model_args):
    """For each contact i: |F(i)| and the largest number of zone half-spaces H_k, k in F(i), that
    one primitive wrench of the STARTING point satisfies (exact, Fractions). The paper's rule
    needs all of them for some wrench."""
    from fractions import Fraction as Fr
    r = load(work, result_name)
    dump = os.path.join(work, result_name + ".wrenches.txt")
    subprocess.run([cg, "quality", "--mesh", mesh, "--contacts", ",".join(map(str, r["contacts"])), *model_args,
                    "--dump-wrenches", dump], check=True, capture_output=True)
    ws = []
    with open(dump) as f:
        for line in f:
            t = line.split()
            ws.append((int(t[0]), [Fr(x) for x in t[1:7]]))
    out = []
    for i, z in enumerate(r["zones"]):
        thr = Fr(z["threshold_squared"])
        F = [[Fr(x) for x in fc["normal"]] for fc in z["facets"]]
        best = 0
        for c, w in ws:
            if c != i:
                continue
            n = 0
            for a in F:
                d = sum(x * y for x, y in zip(a, w))
                if d > 0 and d * d > thr * sum(x * x for x in a):
                    n += 1
            best = max(best, n)
        out.append((len(F), best))
    return out


def where(mesh, faces):
    """Where each contact is: its face's outward normal (axis-aligned on these objects) and centroid."""
    V, F = read_off(mesh)
    out = []
    for f in faces:
        t = V[F[f]]
        n = np.cross(t[1] - t[0], t[2] - t[0])
        n = n / np.linalg.norm(n)
        k = int(np.argmax(np.abs(n)))
        axis = ("+" if n[k] > 0 else "-") + "xyz"[k] if abs(n[k]) > 1 - 1e-9 else "(" + ", ".join(g(x, 2) for x in n) + ")"
        c = t.mean(axis=0)
        out.append(f"{f} on a {axis} face at ({', '.join(g(float(x), 3) for x in c)})")
    return "; ".join(out)


def region_stats(regions, area):
    faces = [len(r) for r in regions]
    ar = [float(sum(area[f] for f in r)) for r in regions]
    return faces, ar


def trivial(faces):
    """True when every region is at most its starting face: nothing to compare."""
    return all(n <= 1 for n in faces)


NT = "not testable (regions are the starting faces only)"


def fmt_regions(faces, ar):
    return " / ".join(f"{n} ({g(a, 3)})" for n, a in zip(faces, ar))


def spread(xs, digits=3):
    """mean +- sd (min-max) of a list."""
    xs = [float(x) for x in xs]
    if not xs:
        return "-"
    sd = float(np.std(xs, ddof=1)) if len(xs) > 1 else 0.0
    return f"{g(float(np.mean(xs)), digits)} +- {g(sd, 2)} ({g(min(xs), digits)}-{g(max(xs), digits)})"


def starts_tables(path, T, verdicts):
    """Tables of papers/reproduction_starts.py's starts.csv: several starting grasps per figure."""
    import csv
    rows = list(csv.DictReader(open(path)))

    def tot(r, key="faces"):
        return sum(float(x) for x in r[key].split())

    def get(fig, conv, seed, setting, dp="0"):
        for r in rows:
            if (r["figure"], r["convention"], r["seed"], r["setting"], r["dp"]) == (fig, conv, seed, setting, dp):
                return r
        return None

    convs = ("paper", "size-free")
    t = ["| convention | starts | nominal: total faces | minimal (mu = 0.1): total faces | minimal / nominal area | starts with smaller minimal regions |",
         "|---|---|---|---|---|---|"]
    for conv in convs:
        seeds = sorted({r["seed"] for r in rows if r["figure"] == "fig3" and r["convention"] == conv}, key=int)
        nom = [get("fig3", conv, k, "nominal") for k in seeds]
        mini = [get("fig3", conv, k, "minimal") for k in seeds]
        ratio = [tot(m, "areas") / tot(n, "areas") for n, m in zip(nom, mini) if tot(n, "areas") > 0]
        smaller = sum(tot(m) < tot(n) for n, m in zip(nom, mini))
        t.append(f"| {conv} | {len(seeds)} | {spread([tot(n) for n in nom])} | {spread([tot(m) for m in mini])} | "
                 f"{spread(ratio)} | {smaller} of {len(seeds)} |")
        if conv == "paper":
            verdicts.append(("Fig. 3 over several starts (primitive rule, rho = 1)",
                             "holds" if smaller == len(seeds) else f"holds for {smaller} of {len(seeds)}",
                             f"minimal/nominal area {spread(ratio)}"))
    T["STARTS_FIG3"] = "\n".join(t)
    T["STARTS_BOX"] = "; ".join(f"seed {k}: {get('fig3', 'paper', k, 'nominal')['contacts']}"
                                for k in sorted({r["seed"] for r in rows if r["figure"] == "fig3"}, key=int))
    t = ["| convention | starts | Q_s SFL / hard | hard: total faces | SFL: total faces | mean gain per region (SFL area / hard area - 1) | starts with a gain |",
         "|---|---|---|---|---|---|---|"]
    for conv in convs:
        seeds = sorted({r["seed"] for r in rows if r["figure"] == "fig4" and r["convention"] == conv}, key=int)
        gains, qs, noless = [], [], 0
        for k in seeds:
            sf, hd = get("fig4", conv, k, "sfl"), get("fig4", conv, k, "hard")
            a_s, a_h = [float(x) for x in sf["areas"].split()], [float(x) for x in hd["areas"].split()]
            noless += all(x >= y for x, y in zip(a_s, a_h))
            per = [x / y - 1 for x, y in zip(a_s, a_h) if y > 0]
            gains.append(100 * float(np.mean(per)) if per else float("nan"))
            qs.append(f"{g(float(sf['q_s']), 3)}/{g(float(hd['q_s']), 3)}")
        t.append(f"| {conv} | {len(seeds)} | {', '.join(qs)} | {spread([tot(get('fig4', conv, k, 'hard')) for k in seeds])} | "
                 f"{spread([tot(get('fig4', conv, k, 'sfl')) for k in seeds])} | {spread(gains)} % | "
                 f"{sum(x > 0 for x in gains)} of {len(seeds)} |")
        T[f"STARTS_FIG4_GAIN_{conv.upper().replace('-', '_')}"] = spread(gains)
        verdicts.append((f"Fig. 4 over several starts (primitive rule, {'rho = 1' if conv == 'paper' else 'size-free'})",
                         "holds" if all(x > 0 for x in gains) else f"holds for {sum(x > 0 for x in gains)} of {len(seeds)}",
                         f"mean gain {spread(gains)} %, paper 42 %; no SFL region smaller than its hard one on "
                         f"{noless} of {len(seeds)} starts"))
    T["STARTS_FIG4"] = "\n".join(t)
    dps = sorted({r["dp"] for r in rows if r["figure"] == "fig8" and r["setting"] == "normal"}, key=float)
    t = ["| convention | starts | nominal | theta = 3 deg, " + " | theta = 3 deg, ".join(f"dp = {d}" for d in dps) + " |",
         "|---|---|---|" + "---|" * len(dps)]
    for conv in convs:
        seeds = sorted({r["seed"] for r in rows if r["figure"] == "fig8" and r["convention"] == conv}, key=int)
        cells = [spread([tot(get("fig8", conv, k, "nominal")) for k in seeds], 3)]
        for d in dps:
            rs = [get("fig8", conv, k, "normal", d) for k in seeds]
            empty = sum(any(int(x) == 0 for x in r["faces"].split()) for r in rs)
            cells.append(spread([tot(r) for r in rs], 3) + (f"; {empty} with an empty region" if empty else ""))
        t.append(f"| {conv} | {len(seeds)} | " + " | ".join(cells) + " |")
        mono = 0
        for k in seeds:
            seq = [tot(get("fig8", conv, k, "nominal"))] + [tot(get("fig8", conv, k, "normal", d)) for d in dps]
            mono += all(a >= b for a, b in zip(seq, seq[1:]))
        if conv == "paper":
            verdicts.append(("Fig. 8 over several starts: more uncertainty (theta = 3 deg, then growing dp) never enlarges a region set",
                             "holds" if mono == len(seeds) else f"holds for {mono} of {len(seeds)}",
                             "total faces, nominal then dp = " + ", ".join(dps)))
    T["STARTS_FIG8"] = "\n".join(t)
    T["STARTS_PART"] = "; ".join(f"seed {k}: {get('fig8', 'paper', k, 'nominal')['contacts']}"
                                 for k in sorted({r["seed"] for r in rows if r["figure"] == "fig8"}, key=int))
    T["STARTS_SECONDS"] = g(sum(float(r["seconds"]) for r in rows), 3)


def main():
    work, out, md_path, cg = sys.argv[1:5]
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(cg)), "python"))
    from certgrasp.render import decimal_text as decimal
    os.makedirs(out, exist_ok=True)
    render = Renderer(cg)
    box, part = os.path.join(work, "parallelepiped.off"), os.path.join(work, "workpiece.off")
    abox, apart = areas(box), areas(part)
    objects = open(os.path.join(work, "objects.txt")).read().strip()
    T = {"OBJECTS": "\n".join("- " + l for l in objects.splitlines())}
    gb, gp = load(work, "grasp_box.json")["grasps"][0], load(work, "grasp_part.json")["grasps"][0]
    T["GRASP_BOX"] = ", ".join(map(str, gb["contacts"]))
    T["GRASP_PART"] = ", ".join(map(str, gp["contacts"]))
    T["GRASP_BOX_WHERE"] = where(box, gb["contacts"])
    T["GRASP_PART_WHERE"] = where(part, gp["contacts"])
    rel = os.path.relpath(out, os.path.dirname(os.path.abspath(md_path)))
    T["DIR"] = rel
    verdicts = []

    for rule in ("paper", "primitive"):
        R = rule.upper()
        # ---------------- Fig. 3
        r3 = load(work, f"fig3_{rule}.json")
        fn, an = region_stats(r3["nominal_regions"], abox)
        fm, am = region_stats(r3["regions"], abox)
        sets = {s["kind"]: s for s in r3["region_sets"]}
        rows = ["| regions | mu | Q_s under this mu | faces per region (area) | total faces | total area |",
                "|---|---|---|---|---|---|"]
        rows.append(f"| nominal | {decimal(sets['nominal']['mu'])} | {g(sets['nominal']['start_quality'], 5)} | {fmt_regions(fn, an)} | {sum(fn)} | {g(sum(an), 4)} |")
        rows.append(f"| minimal (kappa = 2) | {decimal(sets['minimal']['mu'])} | {g(sets['minimal']['start_quality'], 5)} | {fmt_regions(fm, am)} | {sum(fm)} | {g(sum(am), 4)} |")
        T[f"FIG3_{R}"] = "\n".join(rows)
        T[f"FIG3_{R}_QS"] = g(r3["q_s"], 6)
        sub = all(set(a) <= set(b) for a, b in zip(r3["regions"], r3["nominal_regions"]))
        smaller = all(x <= y for x, y in zip(fm, fn)) and sum(fm) < sum(fn)
        T[f"FIG3_{R}_RATIO"] = g(sum(am) / sum(an), 3) if sum(an) else "-"
        verdicts.append((f"Fig. 3 ({rule} rule): the lower friction coefficient gives smaller regions",
                         NT if trivial(fn) else ("holds" if smaller else "does not hold"),
                         f"minimal/nominal area {T[f'FIG3_{R}_RATIO']}; every minimal region inside its nominal one: {'yes' if sub else 'no'}"))
        for which, kind in (("nominal_regions", "nominal"), ("regions", "minimal")):
            render(box, os.path.join(work, f"fig3_{rule}.json"), which, f"{out}/fig3_{kind}_{rule}.png",
                   f"Fig. 3 {kind} regions ({rule} rule): hard finger, mu = {decimal(sets[kind]['mu'])}, m = 8, Q_r = 0.05",
                   group="fig3")

        # ---------------- Fig. 4
        rs, rh = load(work, f"fig4_sfl_{rule}.json"), load(work, f"fig4_hard_{rule}.json")
        fs, as_ = region_stats(rs["regions"], abox)
        fh, ah = region_stats(rh["regions"], abox)
        rows = ["| model | Q_s | faces per region (area) | total faces | total area |", "|---|---|---|---|---|"]
        rows.append(f"| SFL, mu = 0.3, mu_l = 0.5 | {g(rs['q_s'], 5)} | {fmt_regions(fs, as_)} | {sum(fs)} | {g(sum(as_), 4)} |")
        rows.append(f"| hard, mu = 0.3 | {g(rh['q_s'], 5)} | {fmt_regions(fh, ah)} | {sum(fh)} | {g(sum(ah), 4)} |")
        T[f"FIG4_{R}"] = "\n".join(rows)
        per = [a / b - 1 for a, b in zip(as_, ah) if b > 0]
        perf = [a / b - 1 for a, b in zip(fs, fh) if b > 0]
        mean_area = 100 * float(np.mean(per)) if per else float("nan")
        mean_faces = 100 * float(np.mean(perf)) if perf else float("nan")
        T[f"FIG4_{R}_AREA"] = g(mean_area, 3)
        T[f"FIG4_{R}_FACES"] = g(mean_faces, 3)
        T[f"FIG4_{R}_PER"] = ", ".join(g(100 * p, 3) + "%" for p in per)
        sup = all(set(b) <= set(a) for a, b in zip(rs["regions"], rh["regions"]))
        verdicts.append((f"Fig. 4 ({rule} rule): soft-finger (SFL) regions are larger than hard-finger regions",
                         NT if trivial(fs) and trivial(fh) else
                         ("holds" if mean_area > 0 and all(a >= b for a, b in zip(fs, fh)) else ("partly" if mean_area > 0 else "does not hold")),
                         f"mean per-region area increase {T[f'FIG4_{R}_AREA']}% (faces {T[f'FIG4_{R}_FACES']}%), paper 42%; every hard region inside the SFL one: {'yes' if sup else 'no'}"))
        rows = ["| box | Q_s SFL / hard | SFL faces per region | hard faces per region | mean area increase | mean faces increase |",
                "|---|---|---|---|---|---|"]
        for sc, name in ((1, "20 x 15 x 10"), (0.5, "10 x 7.5 x 5"), (0.2, "4 x 3 x 2")):
            suffix = "" if sc == 1 else f"_x{sc:g}"
            a_s, a_h = load(work, f"fig4_sfl{suffix}_{rule}.json"), load(work, f"fig4_hard{suffix}_{rule}.json")
            f_s, ar_s = region_stats(a_s["regions"], abox * sc * sc)
            f_h, ar_h = region_stats(a_h["regions"], abox * sc * sc)
            pa = [x / y - 1 for x, y in zip(ar_s, ar_h) if y > 0]
            pf = [x / y - 1 for x, y in zip(f_s, f_h) if y > 0]
            rows.append(f"| {name} | {g(a_s['q_s'], 5)} / {g(a_h['q_s'], 5)} | {' / '.join(map(str, f_s))} | "
                        f"{' / '.join(map(str, f_h))} | {g(100 * float(np.mean(pa)), 3)} % | {g(100 * float(np.mean(pf)), 3)} % |")
        T[f"FIG4_{R}_SIZES"] = "\n".join(rows)
        T["FIG4_SMALL_GAIN"] = g(100 * float(np.mean(pa)), 3)
        render(box, os.path.join(work, f"fig4_sfl_{rule}.json"), "regions", f"{out}/fig4_sfl_{rule}.png",
               f"Fig. 4 SFL regions ({rule} rule): mu = 0.3, mu_l = 0.5, m = 8, Q_r = 0.03",
               outline=os.path.join(work, f"fig4_hard_{rule}.json"), outline_label="hard-finger regions, same grasp and Q_r",
               group="fig4")
        render(box, os.path.join(work, f"fig4_hard_{rule}.json"), "regions", f"{out}/fig4_hard_{rule}.png",
               f"Fig. 4 hard-finger regions ({rule} rule): mu = 0.3, m = 8, Q_r = 0.03", group="fig4")

        # ---------------- Fig. 8
        rn, rb = load(work, f"fig8_normal_{rule}.json"), load(work, f"fig8_both_{rule}.json")
        f0, a0 = region_stats(rn["nominal_regions"], apart)
        f1, a1 = region_stats(rn["regions"], apart)
        f2, a2 = region_stats(rb["regions"], apart)
        fx, ax_ = region_stats(rn["maximal_regions"], apart) if "maximal_regions" in rn else ([], [])
        setn = {s["kind"]: s for s in rn["region_sets"]}
        setb = {s["kind"]: s for s in rb["region_sets"]}
        rows = ["| regions | mu used | dp | Q_s under this mu | faces per region (area) | total faces | total area |",
                "|---|---|---|---|---|---|---|"]
        rows.append(f"| nominal | 0.3 | 0 | {g(setn['nominal']['start_quality'], 5)} | {fmt_regions(f0, a0)} | {sum(f0)} | {g(sum(a0), 4)} |")
        rows.append(f"| minimal, normal (theta = 3 deg) | {g(setn['minimal']['mu_double'], 6)} | 0 | {g(setn['minimal']['start_quality'], 5)} | {fmt_regions(f1, a1)} | {sum(f1)} | {g(sum(a1), 4)} |")
        rows.append(f"| minimal, normal + position (dp = 0.5) | {g(setb['minimal']['mu_double'], 6)} | 0.5 | {g(setb['minimal']['start_quality'], 5)} | {fmt_regions(f2, a2)} | {sum(f2)} | {g(sum(a2), 4)} |")
        if fx:
            rows.append(f"| maximal, normal (not certified) | {g(setn['maximal']['mu_double'], 6)} | 0 | {g(setn['maximal']['start_quality'], 5)} | {fmt_regions(fx, ax_)} | {sum(fx)} | {g(sum(ax_), 4)} |")
        T[f"FIG8_{R}"] = "\n".join(rows)
        T["MU_MIN_8"] = g(rn["mu_min_double"], 10)
        T["MU_MIN_8_EXACT"] = rn["mu_min"]
        ok1 = sum(f1) <= sum(f0) and all(x <= y for x, y in zip(f1, f0))
        ok2 = sum(f2) <= sum(f1) and all(x <= y for x, y in zip(f2, f1))
        verdicts.append((f"Fig. 8 ({rule} rule): normal-direction uncertainty shrinks the regions",
                         NT if trivial(f0) else ("holds" if ok1 and sum(f1) < sum(f0) else ("no change" if ok1 else "does not hold")),
                         f"total faces {sum(f0)} -> {sum(f1)}"))
        verdicts.append((f"Fig. 8 ({rule} rule): adding position uncertainty shrinks them further",
                         (NT + "; with dp the regions are empty") if trivial(f1) else
                         ("holds" if ok2 and sum(f2) < sum(f1) else ("no change" if ok2 else "does not hold")),
                         f"total faces {sum(f1)} -> {sum(f2)}" + ("; empty regions: " + "; ".join(sorted({x for x in rb.get("empty_reasons", []) if x})) if rb.get("empty") else "")))
        for res, which, kind in ((f"fig8_normal_{rule}.json", "nominal_regions", "nominal"),
                                 (f"fig8_normal_{rule}.json", "regions", "minimal_normal"),
                                 (f"fig8_both_{rule}.json", "regions", "minimal_normal_position")):
            setting = {"nominal": "nominal, theta = 0, dp = 0", "minimal_normal": "minimal, theta = 3 deg, dp = 0",
                       "minimal_normal_position": "minimal, theta = 3 deg, dp = 0.5"}[kind]
            render(part, os.path.join(work, res), which, f"{out}/fig8_{kind}_{rule}.png",
                   f"Fig. 8 ({rule} rule): hard finger, mu = 0.3, m = 8, Q_r = 0.05, {setting}", group="fig8")

    # ---------------- Fig. 3 on the 4 x 3 x 2 box (same start faces)
    rows = ["| rule | nominal faces per region (area) | minimal faces per region (area) | Q_s |", "|---|---|---|---|"]
    for rule in ("paper", "primitive"):
        r = load(work, f"fig3_x0.2_{rule}.json")
        a_small = abox * 0.04
        fn, an = region_stats(r["nominal_regions"], a_small)
        fm, am = region_stats(r["regions"], a_small)
        rows.append(f"| {rule} | {fmt_regions(fn, an)} | {fmt_regions(fm, am)} | {g(r['q_s'], 5)} |")
    T["FIG3_SMALL"] = "\n".join(rows)

    starts_tables(os.path.join(out, "starts.csv"), T, verdicts)

    diag = paper_rule_diagnosis(cg, work, box, "fig4_hard_paper.json", ["--mu", "0.3", "--edges", "8"])
    diag_s = paper_rule_diagnosis(cg, work, box, "fig4_sfl_paper.json",
                                  ["--model", "sfl", "--mu", "0.3", "--mu-torsion", "0.5", "--edges", "8"])
    T["PAPER_DIAG"] = ("hard finger: " + ", ".join(f"{b} of {n}" for n, b in diag) +
                       "; SFL: " + ", ".join(f"{b} of {n}" for n, b in diag_s))
    T["VERDICTS"] = "\n".join(["| claim | verdict | evidence |", "|---|---|---|"] +
                              [f"| {a} | {b} | {c} |" for a, b, c in verdicts])
    T["RENDERER"] = render.name
    f25 = os.path.join(work, "fig2_fig5.txt")
    T["FIG25"] = open(f25).read().strip().split("gives ", 1)[-1] if os.path.exists(f25) else "-"
    t3 = load(work, "fig3_paper.json")["timings"]
    T["TIME_FIG3"] = g(t3["total_seconds"], 3)
    secs = os.path.join(work, "run_seconds")
    T["RUN_SECONDS"] = open(secs).read().strip() if os.path.exists(secs) else "-"
    text = open(os.path.join(HERE, "reproduction_text.md")).read()
    for k, v in T.items():
        text = text.replace("{{" + k + "}}", v)
    with open(md_path, "w") as f:
        f.write(text)
    # small summary for the record (sizes only; the RESULT.json files stay in WORK_DIR)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump({"verdicts": verdicts, "grasp_box": gb["contacts"], "grasp_part": gp["contacts"]}, f, indent=1)


if __name__ == "__main__":
    main()
