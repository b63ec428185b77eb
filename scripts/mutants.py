#!/usr/bin/python3
"""The mutants of scripts/mutants.sh and the file operations on them (standard library only).

Each mutant is one exact text replacement in one file of the certified path: `old` must occur
exactly once in the file (otherwise the mutant is STALE: the list has fallen out of step with the
code and must be updated), and is replaced by `new`, which must still compile. `filter` is an
optional GoogleTest filter (positive patterns only) of the fast suites that exercise the mutated
code; mutants.sh runs it first (to find a killing test quickly) and, when it passes, every other
test of the suite before it reports SURVIVED, so a filter only saves time and can never hide a
survivor.

Subcommands (ROOT is the root of the source copy; BACKUP a directory for the original file):
  list [--only A,B]            the mutants: name, file, description
  names [--only A,B]           their names, one a line (exit 2 on an unknown name)
  check ROOT NAME              exit 0 when the mutant applies, 3 (STALE, reason on stdout) if not
  apply ROOT NAME BACKUP       saves the file to BACKUP and applies the mutant (3 when STALE)
  revert ROOT NAME BACKUP      writes the saved file back (new mtime: ninja rebuilds it) and checks it
  filter NAME                  the mutant's GoogleTest filter ('*' when it has none)
  describe NAME                its one-line description
  failure LOG [--all]          the failing test of a GoogleTest log (FAILED line or the crashing
                               RUN); --all: every failing test, space-separated
  table RESULTS                the results file (tab-separated: name result detail seconds) as a table
  run LOG BASELOG LIMIT -- BINARY ARGS...
                               runs the test binary in its own process group, output to LOG, with a
                               watchdog: a test running longer than max(60 s, 5x + 30 s its time in
                               BASELOG, the unmutated run) or the whole run longer than LIMIT seconds
                               kills the group (the binary and the CLI processes it started) and
                               exits 124 with a TIMEOUT line in LOG; otherwise the binary's status
"""

import os
import re
import signal
import subprocess
import sys
import threading
import time

# Fast suites of each part (the slow CddOracle suite, ~60% of the suite's time, runs in the second
# phase with everything else; these only order the search, see above).
HULL = ("BoundaryCertificate*:FilteredHull.*:ConvexHull*:FloatHull.*:Closure*:CrossCheck.*:"
        "DegenerateGeometry.*:ScaledIntegerVertices.*:OrientOutward.*")
ZONES = "IcrSearchZones.*:IcrRegionGrowing.*:IcrCertification.*:IcrCli.*"
CONTACT = "PrimitiveWrenches*:ContactModel*:IcrUncertainty.*:NormalUncertainty*:Uncertainty*"
QUALITY = "GraspQuality*:Certifies*:QualityCli.*:Sandwich*"

MUTANTS = [
    # --- hull certificate (src/hull/boundary_certificate.cpp) --------------------------------
    dict(
        name="drop-cycle-check",
        file="src/hull/boundary_certificate.cpp",
        desc="certify_cycle accepts any proposal once one simplex has volume (no ridge pairing, "
             "orientation or crowded-ridge check)",
        old="""    if (!any_volume) {
      reason = "every simplex has zero volume";
      return false;
    }
""",
        new="""    if (!any_volume) {
      reason = "every simplex has zero volume";
      return false;
    }
    if (any_volume) return true;  // MUTANT drop-cycle-check
""",
        filter=HULL,
    ),
    dict(
        name="drop-outward-check",
        file="src/hull/boundary_certificate.cpp",
        desc="certify_cycle seeds one simplex with volume per connected component and propagates: "
             "the others may face inwards (only pairing and the crowded sums are checked)",
        old="""    for (int s = 0; s < static_cast<int>(simplices_.size()); ++s)
      if (!simplices_[s].degenerate) {
        eps[s] = simplices_[s].orientation;
        queue.push_back(s);
      }
    while (!queue.empty()) {
      const int s = queue.back();
      queue.pop_back();
      for (auto [t, rel] : adjacent[s]) {
        const int want = rel * eps[s];
        if (eps[t] == 0) {
          eps[t] = want;
          queue.push_back(t);
        } else if (eps[t] != want) {
          reason = "the proposed boundary is not an oriented cycle";
          return false;
        }
      }
    }
""",
        new="""    for (int s0 = 0; s0 < static_cast<int>(simplices_.size()); ++s0) {
      if (simplices_[s0].degenerate || eps[s0] != 0) continue;  // MUTANT drop-outward-check
      eps[s0] = simplices_[s0].orientation;
      queue.push_back(s0);
    while (!queue.empty()) {
      const int s = queue.back();
      queue.pop_back();
      for (auto [t, rel] : adjacent[s]) {
        const int want = rel * eps[s];
        if (eps[t] == 0) {
          eps[t] = want;
          queue.push_back(t);
        } else if (eps[t] != want) {
          reason = "the proposed boundary is not an oriented cycle";
          return false;
        }
      }
    }
    }
""",
        filter=HULL,
    ),
    dict(
        name="drop-supporting-check",
        file="src/hull/boundary_certificate.cpp",
        desc="add_facet accepts a hyperplane with wrenches strictly on both sides",
        old="    if (above && below) {\n",
        new="    if (false && above && below) {  // MUTANT drop-supporting-check\n",
        filter=HULL,
    ),
    dict(
        name="filtered-side-bound",
        file="src/hull/boundary_certificate.cpp",
        desc="filtered_side trusts the double value of a.w - b with no relative error bound "
             "(16 u -> 0)",
        old="const double bound = 16 * kUnit * magnitude + (0x1p-1000 + 2 * kScaledFlush) * coords;",
        new="const double bound = 0 * kUnit * magnitude + (0x1p-1000 + 2 * kScaledFlush) * coords;  // MUTANT filtered-side-bound",
        filter=HULL + ":" + ZONES,
    ),
    # --- closure (src/quality/closure.cpp) -----------------------------------------------------------
    dict(
        name="closure-boundary-as-interior",
        file="src/quality/closure.cpp",
        desc="closure_status treats a facet through the origin (offset 0) as interior",
        old="    on_boundary |= s == 0;\n",
        new="    on_boundary |= false && s == 0;  // MUTANT closure-boundary-as-interior\n",
        filter="Closure*:CrossCheck.*:QualityCli.*:GraspQuality*",
    ),
    # --- quality (src/quality/grasp_quality.cpp) ---------------------------------------------
    dict(
        name="outer-as-inner",
        file="src/quality/grasp_quality.cpp",
        desc="certifies(): the outer linearisation is read like the inner one "
             "(interior -> force_closure)",
        old="  return interior ? Certifies::nothing : Certifies::not_force_closure;\n",
        new="  return interior ? Certifies::force_closure : Certifies::nothing;  // MUTANT outer-as-inner\n",
        filter=QUALITY,
    ),
    dict(
        name="sandwich-upper-is-lower",
        file="src/quality/grasp_quality.cpp",
        desc="the sandwich's certified upper bound Q_outer^2 is replaced by the lower bound "
             "Q_inner^2 (bracket collapsed, still ordered)",
        old="      out.quality_upper_squared = out.outer->exact.quality_squared;\n",
        new="      out.quality_upper_squared = out.inner->exact.quality_squared;  // MUTANT sandwich-upper-is-lower\n",
        filter=QUALITY,
    ),
    # --- contact generator (src/contact/primitive_wrenches.cpp) ------------------------------
    dict(
        name="normal-rounding-wrong-way",
        file="src/contact/primitive_wrenches.cpp",
        desc="inner normal factor q = inv_sqrt_up(s) (q >= 1/|N|: f.n_hat may exceed 1)",
        old="const S q = inner ? P::inv_sqrt_down(s) : P::inv_sqrt_up(s);",
        new="const S q = inner ? P::inv_sqrt_up(s) : P::inv_sqrt_up(s);  // MUTANT normal-rounding-wrong-way",
        filter=CONTACT,
    ),
    dict(
        name="tangent-rounding-wrong-way",
        file="src/contact/primitive_wrenches.cpp",
        desc="inner tangent factor q1 = inv_sqrt_up(t1s) (|u1| may exceed 1)",
        old="const S q1 = inner ? P::inv_sqrt_down(t1s) : P::inv_sqrt_up(t1s / h2);",
        new="const S q1 = inner ? P::inv_sqrt_up(t1s) : P::inv_sqrt_up(t1s / h2);  // MUTANT tangent-rounding-wrong-way",
        filter=CONTACT,
    ),
    # --- uncertainty (src/contact/uncertainty.cpp) -------------------------------------------
    dict(
        name="mu-min-rounding-up",
        file="src/contact/uncertainty.cpp",
        desc="certified_mu_min rounds tan(atan(mu/kappa) - theta) up to a double instead of down",
        old="  const Exact r(round_down(m));\n",
        new="  const Exact r(round_up(m));  // MUTANT mu-min-rounding-up\n",
        filter=CONTACT + ":" + ZONES,
    ),
    dict(
        name="mu-min-ignores-theta",
        file="src/contact/uncertainty.cpp",
        desc="certified_mu_min returns mu/kappa under normal uncertainty theta > 0",
        old="  const Exact m = (base - t) / (1 + base * t);\n",
        new="  const Exact m = base + 0 * t;  // MUTANT mu-min-ignores-theta\n",
        filter=CONTACT + ":" + ZONES,
    ),
    dict(
        name="skip-theta-scale",
        file="src/contact/uncertainty.cpp",
        desc="minimal_model under theta > 0 does not apply the normal-cone force scale",
        old="  return m.force_only().with_force_scale(normal_cone_force_scale(*mu_min, u.theta_degrees));\n",
        new="  return m.force_only();  // MUTANT skip-theta-scale\n",
        filter=CONTACT + ":" + ZONES + ":" + QUALITY,
    ),
    dict(
        name="keep-torsion-under-theta",
        file="src/contact/uncertainty.cpp",
        desc="minimal_model under theta > 0 keeps the soft-finger torsion primitives (no force_only())",
        old="  return m.force_only().with_force_scale(normal_cone_force_scale(*mu_min, u.theta_degrees));\n",
        new="  return m.with_force_scale(normal_cone_force_scale(*mu_min, u.theta_degrees));  // MUTANT keep-torsion-under-theta\n",
        filter=CONTACT + ":" + ZONES + ":" + QUALITY,
    ),
    # --- search zones (src/icr/search_zones.cpp) ---------------------------------------------
    dict(
        name="flip-zone-inequality",
        file="src/icr/search_zones.cpp",
        desc="exact zone test drops a.x > 0: (a.x)^2 > Q_r^2 |a|^2 alone admits wrenches on the "
             "far side",
        old="    if (sgn(A) <= 0) return false;\n",
        new="    if (false && sgn(A) <= 0) return false;  // MUTANT flip-zone-inequality\n",
        filter=ZONES,
    ),
    dict(
        name="zone-tie-inclusive",
        file="src/icr/search_zones.cpp",
        desc="exact zone test (a.x)^2 > Q_r^2 |a|^2 made >= (a wrench exactly on the zone boundary "
             "counts as inside)",
        old="    if (!z.robust()) return A * A > f.threshold;\n",
        new="    if (!z.robust()) return A * A >= f.threshold;  // MUTANT zone-tie-inclusive\n",
        filter=ZONES,
    ),
    dict(
        name="half-qr",
        file="src/icr/search_zones.cpp",
        desc="search_zones builds the zone threshold with Q_r/2 (Q_r^2 |a|^2 / 4)",
        old="      zf.threshold = qr_squared * norm_sq;\n",
        new="      zf.threshold = qr_squared * norm_sq / 4;  // MUTANT half-qr\n",
        filter=ZONES,
    ),
    dict(
        name="robust-zone-weak",
        file="src/icr/search_zones.cpp",
        desc="robust zone test under position uncertainty: D^2 > 4XY weakened to D^2 > XY",
        old="    return D * D > 4 * X * Y;\n",
        new="    return D * D > X * Y;  // MUTANT robust-zone-weak\n",
        filter=ZONES,
    ),
    dict(
        name="zone-filter-margin",
        file="src/icr/search_zones.cpp",
        desc="the semi-static double filter of the zone test answers 'inside' on the rounded "
             "a.x > t, with no error margin",
        old="  if (a - err > t * (1 + 8 * u) + 0x1p-1000) return 1;\n",
        new="  if (a > t) return 1;  // MUTANT zone-filter-margin\n",
        filter=ZONES,
    ),
    # --- interval filter of region growing (src/icr/region_growing.cpp) ----------------------
    dict(
        name="interval-zone-flip",
        file="src/icr/region_growing.cpp",
        desc="interval_zone_test answers yes when the intervals merely overlap "
             "(A2.inf() > thr.sup() -> A2.sup() > thr.inf())",
        old="if (A.inf() > 0 && A2.inf() > threshold.sup()) return Tri::yes;",
        new="if (A.inf() > 0 && A2.sup() > threshold.inf()) return Tri::yes;  // MUTANT interval-zone-flip",
        filter=ZONES,
    ),
    # --- ICR certification flags (src/icr/independent_contact_regions.cpp) -------------------
    dict(
        name="outer-icr-certified",
        file="src/icr/independent_contact_regions.cpp",
        desc="ICRs of the outer linearisation are reported as certified (no not-certified reason)",
        old="    if (s.model.linearisation() != Linearisation::inner)\n      base_reason = ",
        new="    if (false && s.model.linearisation() != Linearisation::inner)  // MUTANT outer-icr-certified\n"
            "      base_reason = ",
        filter=ZONES,
    ),
    dict(
        name="float-icr-certified",
        file="src/icr/independent_contact_regions.cpp",
        desc="ICRs computed in float arithmetic are reported as certified (empty reason)",
        old='    base_reason = "float arithmetic decides in double: the regions are not certified";\n',
        new='    base_reason = "";  // MUTANT float-icr-certified\n',
        filter=ZONES,
    ),
]

BY_NAME = {m["name"]: m for m in MUTANTS}
assert len(BY_NAME) == len(MUTANTS), "duplicate mutant names"
assert all("-" not in m.get("filter", "*") for m in MUTANTS), "filters hold positive patterns only"


def die(msg, code=2):
    print("mutants.py: " + msg, file=sys.stderr)
    sys.exit(code)


def selected(argv):
    """The mutants named by --only A,B (all of them without it), in list order."""
    if not argv:
        return list(MUTANTS)
    if len(argv) != 2 or argv[0] != "--only":
        die("expected --only NAME[,NAME...]")
    names = [n for n in argv[1].split(",") if n]
    unknown = [n for n in names if n not in BY_NAME]
    if unknown:
        die("unknown mutant(s): " + ", ".join(unknown) + " (see --list)")
    return [m for m in MUTANTS if m["name"] in names]


def mutant(name):
    if name not in BY_NAME:
        die("unknown mutant: " + name)
    return BY_NAME[name]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def stale_reason(root, m):
    """None when the mutant applies to ROOT, else why it does not."""
    path = os.path.join(root, m["file"])
    if not os.path.isfile(path):
        return m["file"] + " does not exist"
    count = read(path).decode("utf-8").count(m["old"])
    if count != 1:
        return "old text occurs %d times in %s (must be exactly once)" % (count, m["file"])
    return None


def backup_path(backup, m):
    return os.path.join(backup, m["name"] + ".orig")


def cmd_apply(root, name, backup):
    m = mutant(name)
    reason = stale_reason(root, m)
    if reason:
        print(reason)
        sys.exit(3)
    path = os.path.join(root, m["file"])
    original = read(path)
    os.makedirs(backup, exist_ok=True)
    with open(backup_path(backup, m), "wb") as f:
        f.write(original)
    with open(backup_path(backup, m)[:-5] + ".path", "w", encoding="utf-8") as f:
        f.write(m["file"])
    text = original.decode("utf-8").replace(m["old"], m["new"], 1)
    with open(path, "wb") as f:  # rewritten in place: a new mtime, so ninja recompiles it
        f.write(text.encode("utf-8"))


def cmd_revert(root, name, backup):
    # The file is recorded beside the backup: a leftover of an older list is reverted too.
    saved = os.path.join(backup, name + ".orig")
    recorded = os.path.join(backup, name + ".path")
    if os.path.exists(recorded):
        with open(recorded, encoding="utf-8") as f:
            path = os.path.join(root, f.read())
    else:
        path = os.path.join(root, mutant(name)["file"])
    original = read(saved)
    with open(path, "wb") as f:  # a new mtime (not the old one): the mutated object is rebuilt
        f.write(original)
    if read(path) != original:
        die("could not restore " + path, 4)
    os.remove(saved)
    if os.path.exists(recorded):
        os.remove(recorded)


def cmd_failure(log, every=False):
    """The first failing test of a GoogleTest log; for a crash, the test that was running."""
    try:
        text = read(log).decode("utf-8", "replace")
    except OSError:
        return ""
    timeout = re.search(r"^\[ TIMEOUT  \] (.*): killed by", text, re.M)
    if timeout:
        return timeout.group(1)
    failed = []
    for t in re.findall(r"^\[  FAILED  \] ([A-Za-z_][A-Za-z_0-9/]*\.[A-Za-z_0-9/]+)", text, re.M):
        if t not in failed:
            failed.append(t)
    if failed:
        return " ".join(failed) if every else failed[0]
    running = None
    for line in text.splitlines():
        r = re.match(r"^\[ RUN      \] (\S+)", line)
        if r:
            running = r.group(1)
        elif re.match(r"^\[       OK \] ", line):
            running = None
    if running:
        return "crash in " + running
    return "no test failed (non-zero exit)"


def baseline_seconds(log):
    """Seconds per test of an unmutated GoogleTest log ('[       OK ] A.b (12 ms)')."""
    times = {}
    try:
        text = read(log).decode("utf-8", "replace")
    except OSError:
        return times
    for name, ms in re.findall(r"^\[       OK \] (\S+) \((\d+) ms\)", text, re.M):
        times[name] = int(ms) / 1000.0
    return times


def cmd_run(log, baselog, limit, command):
    base = baseline_seconds(baselog) if baselog != "-" else {}
    limit = float(limit)
    floor = float(os.environ.get("MUTANTS_WATCHDOG_FLOOR", "60"))
    start = time.monotonic()
    state = {"test": None, "since": start, "timeout": None}
    with open(log, "wb") as out:
        proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                start_new_session=True)
        lock = threading.Lock()

        def watchdog():
            while proc.poll() is None:
                time.sleep(2)
                now = time.monotonic()
                with lock:
                    test, since = state["test"], state["since"]
                why = None
                if now - start > limit:
                    why = "the run exceeded %.0f s" % limit
                elif test is not None and base:
                    budget = max(floor, 5 * base.get(test, 12.0) + 30)
                    if now - since > budget:
                        why = "%s ran %.0f s (unmutated: %.1f s)" % (test, now - since, base.get(test, -1))
                if why:
                    with lock:
                        state["timeout"] = why
                    try:
                        os.killpg(proc.pid, signal.SIGKILL)  # the group this run created
                    except ProcessLookupError:
                        pass
                    return

        def stop(signum, frame):  # the group has its own session: Ctrl-C does not reach it
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            sys.exit(128 + signum)

        signal.signal(signal.SIGINT, stop)
        signal.signal(signal.SIGTERM, stop)
        threading.Thread(target=watchdog, daemon=True).start()
        for line in proc.stdout:
            out.write(line)
            out.flush()
            r = re.match(rb"^\[ RUN      \] (\S+)", line)
            with lock:
                if r:
                    state["test"], state["since"] = r.group(1).decode("utf-8", "replace"), time.monotonic()
                elif line.startswith(b"[       OK ]") or line.startswith(b"[  FAILED  ]"):
                    state["test"] = None
        rc = proc.wait()
        if state["timeout"]:
            out.write(("\n[ TIMEOUT  ] %s: killed by scripts/mutants.py\n" % state["timeout"]).encode())
            return 124
    return 128 - rc if rc < 0 else rc  # killed by signal N: 128 + N, as a shell reports it


def cmd_table(results):
    rows = []
    with open(results, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if line:
                rows.append(line.split("\t"))
    header = ["mutant", "result", "seconds", "detail"]
    body = [[r[0], r[1], r[3], r[2]] for r in rows]
    widths = [max(len(x[i]) for x in [header] + body) for i in range(3)]
    out = []
    for r in [header] + body:
        out.append("  ".join(r[i].ljust(widths[i]) for i in range(3)) + "  " + r[3])
    counts = {}
    for r in rows:
        key = r[1].split(" ")[0]
        counts[key] = counts.get(key, 0) + 1
    out.append("")
    out.append("%d mutants: %s" % (len(rows), ", ".join("%d %s" % (v, k) for k, v in sorted(counts.items()))))
    print("\n".join(out))


def main(argv):
    if not argv:
        die("expected a subcommand (see the header of scripts/mutants.py)")
    cmd, args = argv[0], argv[1:]
    if cmd == "list":
        for m in selected(args):
            print("%-28s %-42s %s" % (m["name"], m["file"], m["desc"]))
    elif cmd == "names":
        for m in selected(args):
            print(m["name"])
    elif cmd == "check" and len(args) == 2:
        reason = stale_reason(args[0], mutant(args[1]))
        if reason:
            print(reason)
            sys.exit(3)
    elif cmd == "apply" and len(args) == 3:
        cmd_apply(*args)
    elif cmd == "revert" and len(args) == 3:
        cmd_revert(*args)
    elif cmd == "filter" and len(args) == 1:
        print(mutant(args[0]).get("filter", "*"))
    elif cmd == "describe" and len(args) == 1:
        print(mutant(args[0])["desc"])
    elif cmd == "failure" and len(args) in (1, 2) and args[1:] in ([], ["--all"]):
        print(cmd_failure(args[0], args[1:] == ["--all"]))
    elif cmd == "table" and len(args) == 1:
        cmd_table(args[0])
    elif cmd == "run" and len(args) >= 5 and args[3] == "--":
        sys.exit(cmd_run(args[0], args[1], args[2], args[4:]))
    else:
        die("bad arguments: " + " ".join(argv))


if __name__ == "__main__":
    main(sys.argv[1:])
