#!/usr/bin/python3
"""Reads Google Benchmark JSON (--benchmark_format=json) and prints a Markdown table of CPU
times with ratios against a baseline benchmark family, matched by argument.

usage: ratio_table.py RESULTS.json BASELINE_PREFIX [cpu|real]
  e.g. ratio_table.py q.json BM_QualityFloat
The third argument picks the time column: cpu (default) or real, which is the manual time of
benchmarks that use UseManualTime (icr_benchmark: the region growing alone).
"""
import json
import sys


def main():
    path, baseline = sys.argv[1], sys.argv[2]
    column = (sys.argv[3] if len(sys.argv) > 3 else "cpu") + "_time"
    data = json.load(open(path))
    rows = {}
    for b in data["benchmarks"]:
        name = b["name"].split("/iterations")[0]
        family, _, arg = name.partition("/")
        rows.setdefault(arg, {})[family] = b
    families = sorted({f for r in rows.values() for f in r})
    ctx = data["context"]
    print(f"Machine: {ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz, host {ctx.get('host_name')}, "
          f"{ctx.get('date')}\n")
    print("| arg | " + " | ".join(f"{f} (ms {'CPU' if column == 'cpu_time' else 'real'})" for f in families) + " | " +
          " | ".join(f"{f} / {baseline}" for f in families if f != baseline) + " | facets |")
    print("|" + "---|" * (2 * len(families) + 1))
    for arg in sorted(rows, key=lambda a: int(a) if a.isdigit() else a):
        r = rows[arg]
        ms = {f: r[f][column] * {"ns": 1e-6, "us": 1e-3, "ms": 1, "s": 1e3}[r[f]["time_unit"]]
              for f in r}
        base = ms.get(baseline)
        cells = [f"{ms[f]:.2f}" if f in ms else "-" for f in families]
        ratios = [f"{ms[f] / base:.1f}x" if f in ms and base else "-" for f in families if f != baseline]
        facets = next((str(int(r[f].get("facets", 0))) for f in r if "facets" in r[f]), "-")
        print(f"| {arg} | " + " | ".join(cells) + " | " + " | ".join(ratios) + f" | {facets} |")


if __name__ == "__main__":
    main()
