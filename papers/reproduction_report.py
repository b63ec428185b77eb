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

    def __call__(self, mesh, result, which, png, title):
        if self.native:
            regions = {"regions": "certified", "nominal_regions": "nominal", "maximal_regions": "maximal"}[which]
            r = subprocess.run([self.cg, "render", result, "--png", png, "--mesh", mesh, "--regions", regions,
                                "--title", title, "-q"], capture_output=True, text=True)
            if r.returncode == 0:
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


def main():
    work, out, md_path, cg = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    render = Renderer(cg)
    box, part = os.path.join(work, "parallelepiped.off"), os.path.join(work, "workpiece.off")
    abox, apart = areas(box), areas(part)
    objects = open(os.path.join(work, "objects.txt")).read().strip()
    T = {"OBJECTS": "\n".join("- " + l for l in objects.splitlines())}
    gb, gp = load(work, "grasp_box.json")["grasps"][0], load(work, "grasp_part.json")["grasps"][0]
    T["GRASP_BOX"] = ", ".join(map(str, gb["contacts"]))
    T["GRASP_PART"] = ", ".join(map(str, gp["contacts"]))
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
        rows.append(f"| nominal | {sets['nominal']['mu']} | {g(sets['nominal']['start_quality'], 5)} | {fmt_regions(fn, an)} | {sum(fn)} | {g(sum(an), 4)} |")
        rows.append(f"| minimal (kappa = 2) | {sets['minimal']['mu']} | {g(sets['minimal']['start_quality'], 5)} | {fmt_regions(fm, am)} | {sum(fm)} | {g(sum(am), 4)} |")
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
                   f"Fig. 3 {kind} ({rule} rule), mu = {sets[kind]['mu']}, Q_r = 0.05")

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
        render(box, os.path.join(work, f"fig4_sfl_{rule}.json"), "regions", f"{out}/fig4_sfl_{rule}.png",
               f"Fig. 4 SFL ({rule} rule), mu = 0.3, mu_l = 0.5, Q_r = 0.03")
        render(box, os.path.join(work, f"fig4_hard_{rule}.json"), "regions", f"{out}/fig4_hard_{rule}.png",
               f"Fig. 4 hard ({rule} rule), mu = 0.3, Q_r = 0.03")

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
            render(part, os.path.join(work, res), which, f"{out}/fig8_{kind}_{rule}.png",
                   f"Fig. 8 {kind.replace('_', ' ')} ({rule} rule)")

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
