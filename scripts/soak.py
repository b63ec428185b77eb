#!/usr/bin/python3
"""Soak runs of certgrasp: a long mixed workload with constant memory and whole-or-absent outputs.

    scripts/soak.py --build build --mode both --duration 300 [--seed 1]

Run by scripts/soak.sh (which fetches the real test meshes first); docs/robustness.md, section
"Soak runs", has the figures of the last run.

Mode `cli`: one child process per run of the build's `certgrasp`, in a loop until the time is up,
drawn with a fixed seed from five kinds:
  good     quality (hard, sfl, float, sandwich, --dump-wrenches), icr (small settings, --out, --ply,
           1 or 2 threads) and grasp (few restarts) on real meshes (build/test-data: elephant,
           fandisk, elephant-with-holes with a centre; data/: box, cylinder, ellipsoid, cube):
           exit 0 (grasp also 3, "none found"), stdout and output files parse and are whole,
           the answer is the same as the first run of the same command;
  bad      input errors: missing, empty, directory, lying or out-of-range meshes, bad option
           values, unknown options, grasps that are not force closure, open or inconsistently
           oriented meshes, malformed wrench files: exit 1, 2 or 3 and one `certgrasp: error:` line;
  fuzzed   truncated or byte-flipped copies of real meshes: exit 0, 1, 2 or 3;
  cancel   a longer good run sent SIGINT or SIGTERM after a random delay: exit 0 or 128 + signal
           (or death by that signal when it came before main() installed the handler: counted
           apart); every output either absent or whole.
Every run: never exit 4, never another signal, no sanitizer report on stderr, no `*.tmp-*` file
left. The peak RSS of each child (GNU time's %M) is recorded per command; memory must not grow
with the run index (the good runs of the last quarter of the soak against the first quarter, and
against the first run of the same command).

Mode `python`: ONE process imports the module from BUILD/python and loops over grasp_quality,
wrench_quality and small independent_contact_regions calls on the same meshes (answers compared
with the first call), typed errors on bad input (InputError, FileError, GeometryError; never
InternalError, never another exception), fresh objects built and dropped, and cancellation: a
threading.Timer sends SIGINT to the process during a long call (synthesize, ICR); either outcome
is accepted and counted: KeyboardInterrupt from inside the call ("interrupted": sooner than half
the call's shortest uninterrupted time), or the call finishing its work (the KeyboardInterrupt then
comes on its way out, "at its end", or after it). VmRSS is sampled every --sample-every calls; after
the warm-up (the first fifth of the time) the last sample must not exceed the first by more than
--rss-tolerance-mb.

--wrap runs every CLI child under a command prefix, e.g. valgrind's memcheck (its error summary
and --error-exitcode count as failures); --meshes keeps the slow wrapped runs to small meshes.

Exit status 0 when every check held, 1 otherwise (2 for bad arguments). Outputs go to a temporary
directory removed at the end.
"""

import argparse
import json
import os
import random
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from fractions import Fraction

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SANITIZER_REPORT = re.compile(r"(AddressSanitizer|LeakSanitizer|ThreadSanitizer|UndefinedBehaviorSanitizer|"
                              r"runtime error:|ERROR SUMMARY: [1-9])")  # the last one: valgrind (--wrap)
MAX_FAILURES_SHOWN = 20
MIN_RSS_SAMPLES = 20  # fewer good runs in a quarter of the soak: the RSS figures are shown, not judged


class Tally:
    """Counts of runs and outcomes per kind, failures, and peak RSS per command key."""

    def __init__(self):
        self.counts = {}
        self.failures = []
        self.rss = {}  # key -> [(run index, peak RSS in KiB)]
        self.runs = 0

    def count(self, kind, outcome):
        self.counts.setdefault(kind, {}).setdefault(outcome, 0)
        self.counts[kind][outcome] += 1

    def fail(self, what, detail):
        self.failures.append(f"{what}: {detail}")
        if len(self.failures) <= MAX_FAILURES_SHOWN:
            print(f"soak: FAIL {what}: {detail}", file=sys.stderr, flush=True)

    def report(self, title):
        print(f"== {title}: {self.runs} runs")
        for kind in sorted(self.counts):
            outcomes = ", ".join(f"{k} {v}" for k, v in sorted(self.counts[kind].items()))
            print(f"  {kind:8} {sum(self.counts[kind].values()):6}  ({outcomes})")


# ---------------------------------------------------------------------------------------------
# Meshes and whole-output checks

def meshes(test_data, only=None):
    """(name, path, object options of the CLI) of the real meshes (those named in `only` when
    given); missing files are left out."""
    td = test_data
    out = [
        ("box", os.path.join(SOURCE_DIR, "data", "box.off"), []),
        ("cylinder", os.path.join(SOURCE_DIR, "data", "cylinder.off"), []),
        ("ellipsoid", os.path.join(SOURCE_DIR, "data", "ellipsoid.off"), []),
        ("cube", os.path.join(SOURCE_DIR, "data", "cube.off"), []),
        ("elephant", os.path.join(td, "elephant.off"), ["--rho", "auto"]),
        ("fandisk", os.path.join(td, "fandisk.off"), ["--rho", "auto"]),
    ]
    holes = os.path.join(td, "elephant-with-holes.off")
    if os.path.exists(holes):
        out.append(("elephant-with-holes", holes, ["--rho", "auto", "--center", vertex_mean(holes)]))
    if only:
        out = [m for m in out if m[0] in only]
    missing = [name for name, path, _ in out if not os.path.exists(path)]
    if missing:
        print(f"soak: meshes not found, left out: {', '.join(missing)} (run scripts/fetch_test_data.sh)",
              file=sys.stderr)
    return [m for m in out if os.path.exists(m[1])]


def vertex_mean(path):
    """The mean of an OFF file's vertices as 'x,y,z' (a reference point inside the elephant)."""
    with open(path) as f:
        tokens = [t for line in f for t in line.split("#")[0].split()]
    assert tokens[0] == "OFF"
    n = int(tokens[1])
    xyz = [float(t) for t in tokens[4:4 + 3 * n]]
    return ",".join(repr(sum(xyz[k::3]) / n) for k in range(3))


def ply_is_whole(path):
    """An ASCII PLY as certgrasp writes it: header counts match the lines, last line complete."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n") or b"end_header\n" not in data:
        return False
    header, body = data.split(b"end_header\n", 1)
    counts = [int(m) for m in re.findall(rb"element \w+ (\d+)", header)]
    return len(body.splitlines()) == sum(counts)


def wrench_file_is_whole(path, expected_rows):
    """A --dump-wrenches file: a contact column and six exact numbers per row, all rows there."""
    rows = 0
    with open(path) as f:
        text = f.read()
    if text and not text.endswith("\n"):
        return False
    for line in text.splitlines():
        line = line.split("#")[0].split()
        if not line:
            continue
        if len(line) != 7:
            return False
        [Fraction(x) for x in line]
        rows += 1
    return expected_rows is None or rows == expected_rows


def check_output(path, kind, expected_rows=None):
    """None when the output file is whole (or absent and allowed), else what is wrong."""
    try:
        if kind == "json":
            with open(path) as f:
                json.load(f)
        elif kind == "ply":
            if not ply_is_whole(path):
                return "not a whole PLY"
        elif kind == "wrenches":
            if not wrench_file_is_whole(path, expected_rows):
                return "not a whole wrench file"
    except (ValueError, ZeroDivisionError) as e:
        return f"does not parse: {e}"
    return None


# ---------------------------------------------------------------------------------------------
# CLI soak

class Child:
    """The outcome of one child process: exit code (-N: signal N), stdout, stderr, peak RSS (KiB)."""

    def __init__(self, code, stdout, stderr, maxrss_kb, seconds, timed_out):
        self.code, self.stdout, self.stderr = code, stdout, stderr
        self.maxrss_kb, self.seconds, self.timed_out = maxrss_kb, seconds, timed_out


def child_of(pid):
    """The pid of the process `pid` started (None while there is none)."""
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            kids = f.read().split()
    except OSError:
        return None
    return int(kids[0]) if kids else None


def run_child(argv, workdir, timeout, signal_after=None, wrap=()):
    """Runs argv under /usr/bin/time with stdout/stderr in files; optionally sends (delay, signal)
    to it (to argv's process, not to time's).

    The peak RSS comes from GNU time, not from os.wait4 here: a child's ru_maxrss counts the
    memory of the process it was forked from (this Python process) until its exec."""
    out_path, err_path = os.path.join(workdir, "stdout"), os.path.join(workdir, "stderr")
    time_path = os.path.join(workdir, "time")
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        start = time.monotonic()
        p = subprocess.Popen(["/usr/bin/time", "-f", "maxrss %M", "-o", time_path, *wrap, *argv], stdout=out,
                             stderr=err, stdin=subprocess.DEVNULL, cwd=workdir)

    def send(sig):
        while p.poll() is None:
            kid = child_of(p.pid)
            if kid is not None:
                os.kill(kid, sig)
                return
            time.sleep(0.001)

    timed_out = False
    try:
        if signal_after is not None:
            delay, sig = signal_after
            try:
                p.wait(delay)
            except subprocess.TimeoutExpired:
                send(sig)
        p.wait(timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        send(signal.SIGKILL)
        p.wait()
    seconds = time.monotonic() - start
    with open(out_path, "rb") as f:
        stdout = f.read().decode("utf-8", "replace")
    with open(err_path, "rb") as f:
        stderr = f.read().decode("utf-8", "replace")
    with open(time_path) as f:
        report = f.read()
    for path in (out_path, err_path, time_path):
        os.remove(path)
    code = 0
    if m := re.search(r"Command terminated by signal (\d+)", report):
        code = -int(m.group(1))
    elif m := re.search(r"Command exited with non-zero status (\d+)", report):
        code = int(m.group(1))
    maxrss = int(re.search(r"maxrss (\d+)", report).group(1))
    return Child(code, stdout, stderr, maxrss, seconds, timed_out)


class CliSoak:
    def __init__(self, args, work, rng, tally):
        self.cli = os.path.join(args.build, "certgrasp")
        self.args, self.work, self.rng, self.tally = args, work, rng, tally
        self.meshes = meshes(args.test_data, args.meshes)
        self.grasps = {}        # mesh name -> force-closure contacts (from the setup grasp runs)
        self.answers = {}       # command key -> the first answer (determinism)
        self.fuzzed = []        # paths of truncated / byte-flipped copies
        self.broken = {}        # name -> path of a certainly broken mesh
        self.rundir = os.path.join(work, "run")
        os.makedirs(self.rundir)

    # -- set-up ---------------------------------------------------------------------------
    def setup(self):
        for name, path, opts in self.meshes:
            argv = [self.cli, "grasp", "--mesh", path, *opts, "--fingers", "4", "--mu", "1/2", "--edges", "4",
                    "--restarts", "4", "--iterations", "30", "--no-verify", "--json", "--quiet", "--seed", "1"]
            c = self.run("setup", f"grasp {name}", argv, expect={0, 3})
            if c is not None and c.code == 0:
                self.grasps[name] = json.loads(c.stdout)["grasps"][0]["contacts"]
        print("soak: force-closure grasps found by the set-up: "
              + ", ".join(f"{k} {v}" for k, v in self.grasps.items()), flush=True)
        if not self.grasps:
            self.tally.fail("setup", "no force-closure grasp on any mesh")
        self.make_broken_meshes()

    def make_broken_meshes(self):
        d = os.path.join(self.work, "broken")
        os.makedirs(d)

        def write(name, data):
            p = os.path.join(d, name)
            with open(p, "wb") as f:
                f.write(data)
            return p

        box = open(os.path.join(SOURCE_DIR, "data", "box.off"), "rb").read()
        lines = [line for line in box.decode().splitlines(keepends=True) if not line.startswith("#")]
        v, f, _ = (int(x) for x in lines[1].split())
        self.broken["empty"] = write("empty.off", b"")
        self.broken["header-only"] = write("header.off", b"OFF\n")
        self.broken["more-vertices-announced"] = write(
            "more-vertices.off", ("OFF\n" + f"{v + 1} {f} 0\n" + "".join(lines[2:])).encode())
        face_out_of_range = lines[:2 + v] + [f"3 0 1 {v + 5}\n"] + lines[3 + v:]
        self.broken["face-index-out-of-range"] = write("face-range.off", "".join(face_out_of_range).encode())
        nan_vertex = lines[:2] + ["nan 0 0\n"] + lines[3:]
        self.broken["nan-vertex"] = write("nan.off", "".join(nan_vertex).encode())
        self.broken["binary-garbage"] = write("garbage.off", bytes(self.rng.randrange(256) for _ in range(4096)))
        self.broken["directory"] = d
        self.broken["missing"] = os.path.join(d, "no-such-mesh.off")
        bad_wrenches = write("bad-wrenches.txt", b"1 0 0 0 0 0\n0 1 0 0 0\n")
        self.broken["bad-wrench-file"] = bad_wrenches
        # Truncated and byte-flipped copies of the real meshes (may even still read: exit 0 allowed).
        for name, path, _ in self.meshes:
            data = open(path, "rb").read()
            for k in range(3):
                cut = self.rng.randrange(len(data) // 10, len(data))
                self.fuzzed.append((name, write(f"{name}-truncated-{k}.off", data[:cut])))
                flipped = bytearray(data)
                for _ in range(self.rng.randrange(1, 6)):
                    flipped[self.rng.randrange(len(flipped))] = self.rng.choice(b"0123456789-.e# \nxOFF")
                self.fuzzed.append((name, write(f"{name}-flipped-{k}.off", bytes(flipped))))

    # -- one run and its checks -------------------------------------------------------------
    def run(self, kind, key, argv, expect, outputs=(), signal_after=None, answer=None, rss_key=None):
        """Runs one child and checks it; returns the Child (None on failure). `key` names the
        command for the answer check, `rss_key` (default: key) for the peak RSS table."""
        tally = self.tally
        tally.runs += 1
        c = run_child(argv, self.rundir, self.args.timeout, signal_after, self.args.wrap)
        what = f"{kind} {key} (run {tally.runs}: {' '.join(argv[1:])})"
        problems = []
        sig = signal_after[1] if signal_after else None
        if c.timed_out:
            problems.append(f"killed after the timeout of {self.args.timeout} s")
        elif SANITIZER_REPORT.search(c.stderr):
            problems.append("sanitizer report: " + c.stderr[-3000:])
        elif c.code == 4:
            problems.append("exit 4 (internal error): " + c.stderr.strip()[-500:])
        elif c.code < 0 and c.code != -(sig or 0):
            problems.append(f"killed by signal {-c.code}: {c.stderr.strip()[-500:]}")
        elif c.code >= 0 and c.code not in expect and not (sig and c.code == 128 + sig):
            problems.append(f"exit {c.code}, expected one of {sorted(expect)}: {c.stderr.strip()[-500:]}")
        elif c.code > 0 and not re.search(r"^certgrasp: error: ", c.stderr, re.M):
            problems.append(f"exit {c.code} without a 'certgrasp: error:' line: {c.stderr.strip()[-500:]}")
        # Outputs: whole (present on success unless optional) or absent; never a temporary left.
        leftovers = [n for n in os.listdir(self.rundir) if ".tmp-" in n]
        if leftovers:
            problems.append(f"temporary files left: {leftovers}")
        for path, okind, rows in outputs:
            if os.path.exists(path):
                bad = check_output(path, okind, rows)
                if bad:
                    problems.append(f"{os.path.basename(path)} {bad}")
            elif c.code == 0 and kind != "fuzzed":
                problems.append(f"{os.path.basename(path)} missing after exit 0")
        stdout_json = None
        if c.code == 0 and argv[1] in ("quality", "grasp") and "--json" in argv and not problems:
            try:
                stdout_json = json.loads(c.stdout)
            except ValueError as e:
                problems.append(f"stdout is not whole JSON: {e}")
        elif c.code != 0 and c.stdout.strip() and "--json" in argv:
            try:
                json.loads(c.stdout)
            except ValueError as e:
                problems.append(f"partial JSON on stdout after exit {c.code}: {e}")
        if answer and c.code == 0 and not problems:
            got = answer(stdout_json)
            first = self.answers.setdefault(key, got)
            if got != first:
                problems.append(f"answer {got!r} differs from the first run's {first!r}")
        for n in os.listdir(self.rundir):
            p = os.path.join(self.rundir, n)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
        if problems:
            tally.fail(what, "; ".join(problems))
            tally.count(kind, "FAILED")
            return None
        outcome = "exit 0" if c.code == 0 else (f"signal {-c.code} before the handler" if c.code < 0
                                                 else f"exit {c.code}")
        tally.count(kind, outcome)
        if kind == "good" and c.code == 0:
            tally.rss.setdefault(rss_key or key, []).append((tally.runs, c.maxrss_kb))
        return c

    # -- the kinds ---------------------------------------------------------------------------
    def mesh_with_grasp(self):
        name = self.rng.choice(sorted(self.grasps))
        path, opts = next((p, o) for n, p, o in self.meshes if n == name)
        return name, path, opts, ",".join(map(str, self.grasps[name]))

    def good_quality(self):
        name, path, opts, contacts = self.mesh_with_grasp()
        variant = self.rng.choice(["hard4", "hard8", "sfl4", "float", "sandwich", "dump"])
        extra = {"hard4": ["--edges", "4"], "hard8": ["--edges", "8"],
                 "sfl4": ["--model", "sfl", "--mu-torsion", "1/10", "--edges", "4"],
                 "float": ["--edges", "4", "--arith", "float"],
                 "sandwich": ["--edges", "4", "--linearisation", "sandwich"],
                 "dump": ["--edges", "4", "--dump-wrenches", os.path.join(self.rundir, "w.txt")]}[variant]
        outputs = []
        if variant == "dump":
            outputs.append((os.path.join(self.rundir, "w.txt"), "wrenches", 4 * len(contacts.split(","))))
        argv = [self.cli, "quality", "--mesh", path, *opts, "--contacts", contacts, "--mu", "1/2", *extra, "--json"]
        self.run("good", f"quality {name} {variant}", argv, {0}, outputs,
                 answer=lambda j: (j["force_closure"], j.get("quality_squared"), j.get("quality_lower_squared")))

    def good_icr(self):
        name, path, opts, contacts = self.mesh_with_grasp()
        threads = self.rng.choice(["1", "2"])
        out, ply = os.path.join(self.rundir, "r.json"), os.path.join(self.rundir, "r.ply")
        argv = [self.cli, "icr", "--mesh", path, *opts, "--contacts", contacts, "--mu", "1/2", "--edges", "4",
                "--alpha", "1/2", "--threads", threads, "--quiet", "--out", out, "--ply", ply]

        def regions(_):  # called before the run directory is emptied
            with open(out) as f:
                return json.load(f)["regions"]

        # The regions do not depend on the number of threads: one key for both.
        self.run("good", f"icr {name}", argv, {0}, [(out, "json", None), (ply, "ply", None)], answer=regions,
                 rss_key=f"icr {name} threads {threads}")

    def good_grasp(self):
        name, path, opts = self.rng.choice(self.meshes)
        seed = str(self.rng.randrange(1, 4))
        argv = [self.cli, "grasp", "--mesh", path, *opts, "--fingers", "4", "--mu", "1/2", "--edges", "4",
                "--restarts", "1", "--iterations", "15", "--seed", seed, "--json", "--quiet"]
        if self.rng.random() < 0.5:
            argv.append("--no-verify")
        self.run("good", f"grasp {name} seed {seed} {argv[-1]}", argv, {0, 3},
                 answer=lambda j: [g["contacts"] for g in j["grasps"]])

    def bad(self):
        b = self.broken
        box = os.path.join(SOURCE_DIR, "data", "box.off")
        g = "2140,2212,2408,2646"
        out = os.path.join(self.rundir, "r.json")
        q = [self.cli, "quality", "--mesh"]
        cases = [
            ("missing mesh", q + [b["missing"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("directory as mesh", q + [b["directory"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("empty mesh", q + [b["empty"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("header-only mesh", q + [b["header-only"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("vertex count lies", q + [b["more-vertices-announced"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("face index out of range", q + [b["face-index-out-of-range"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("nan vertex", q + [b["nan-vertex"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("binary garbage", q + [b["binary-garbage"], "--contacts", "0,1,2", "--mu", "1/2"]),
            ("mu negative", q + [box, "--contacts", g, "--mu", "-1"]),
            ("mu zero", q + [box, "--contacts", g, "--mu", "0"]),
            ("mu not a number", q + [box, "--contacts", g, "--mu", "abc"]),
            ("two cone edges", q + [box, "--contacts", g, "--mu", "1/2", "--edges", "2"]),
            ("huge edge count", q + [box, "--contacts", g, "--mu", "1/2", "--edges", "1000000"]),
            ("repeated contact", q + [box, "--contacts", "2140,2140,2408", "--mu", "1/2"]),
            ("contact out of range", q + [box, "--contacts", "2140,99999999,2408", "--mu", "1/2"]),
            ("contact not a number", q + [box, "--contacts", "a,b,c", "--mu", "1/2"]),
            ("rho negative", q + [box, "--contacts", g, "--mu", "1/2", "--rho", "-1"]),
            ("centre with two coordinates", q + [box, "--contacts", g, "--mu", "1/2", "--center", "1,2"]),
            ("unknown arithmetic", q + [box, "--contacts", g, "--mu", "1/2", "--arith", "double"]),
            ("unknown model", q + [box, "--contacts", g, "--mu", "1/2", "--model", "xyz"]),
            ("sfe J = 0", q + [box, "--contacts", g, "--mu", "1/2", "--model", "sfe", "--mu-torsion", "1/10",
                               "--J", "0"]),
            ("kappa below 1", q + [box, "--contacts", g, "--mu", "1/2", "--kappa", "1/2"]),
            ("normal uncertainty 90", q + [box, "--contacts", g, "--mu", "1/2", "--normal-uncertainty", "90"]),
            ("unknown option", q + [box, "--contacts", g, "--mu", "1/2", "--frobnicate"]),
            ("malformed wrench file", [self.cli, "quality", "--wrenches", b["bad-wrench-file"]]),
            ("inconsistently oriented mesh", q + [os.path.join(self.args.test_data, "cube-shuffled.off"),
                                                  "--contacts", "0,1,2", "--mu", "1/2"]),
            ("open mesh without centre", q + [os.path.join(self.args.test_data, "elephant-with-holes.off"),
                                              "--contacts", "0,1,2", "--mu", "1/2"]),
            ("icr alpha 2", [self.cli, "icr", "--mesh", box, "--contacts", g, "--mu", "1/2", "--alpha", "2",
                             "--out", out]),
            ("icr alpha and qr missing", [self.cli, "icr", "--mesh", box, "--contacts", g, "--mu", "1/2",
                                          "--out", out]),
            ("icr without --out", [self.cli, "icr", "--mesh", box, "--contacts", g, "--mu", "1/2", "--alpha", "1/2"]),
            ("icr start not force closure", [self.cli, "icr", "--mesh", box, "--contacts", "2140,2139", "--mu",
                                             "1/2", "--alpha", "1/2", "--out", out, "--quiet"]),
            ("icr output directory missing", [self.cli, "icr", "--mesh", box, "--contacts", g, "--mu", "1/2",
                                              "--edges", "4", "--alpha", "1/2", "--quiet",
                                              "--out", os.path.join(self.rundir, "no-such-dir", "r.json")]),
            ("icr negative threads", [self.cli, "icr", "--mesh", box, "--contacts", g, "--mu", "1/2", "--alpha",
                                      "1/2", "--threads", "-1", "--out", out, "--quiet"]),
            ("grasp one finger", [self.cli, "grasp", "--mesh", box, "--fingers", "1", "--mu", "1/2", "--quiet"]),
            ("grasp restarts not a number", [self.cli, "grasp", "--mesh", box, "--fingers", "4", "--mu", "1/2",
                                             "--restarts", "many", "--quiet"]),
        ]
        cases = [(label, argv) for label, argv in cases  # test-data meshes that could not be fetched
                 if not argv[3].startswith(self.args.test_data) or os.path.exists(argv[3])]
        label, argv = self.rng.choice(cases)
        self.run("bad", label, argv, {1, 2, 3}, [(out, "json", None)])

    def fuzz(self):
        name, path = self.rng.choice(self.fuzzed)
        contacts = self.grasps.get(name, [0, 1, 2, 3])
        out = os.path.join(self.rundir, "r.json")
        opts = next(o for n, _, o in self.meshes if n == name)
        if self.rng.random() < 0.7:
            argv = [self.cli, "quality", "--mesh", path, *opts, "--contacts", ",".join(map(str, contacts)),
                    "--mu", "1/2", "--edges", "4", "--json"]
        else:
            argv = [self.cli, "icr", "--mesh", path, *opts, "--contacts", ",".join(map(str, contacts)), "--mu",
                    "1/2", "--edges", "4", "--alpha", "1/2", "--quiet", "--threads", "1", "--out", out]
        self.run("fuzzed", f"{argv[1]} {os.path.basename(path)}", argv, {0, 1, 2, 3}, [(out, "json", None)])

    def cancel(self):
        name, path, opts, contacts = self.mesh_with_grasp()
        out, ply = os.path.join(self.rundir, "r.json"), os.path.join(self.rundir, "r.ply")
        w = os.path.join(self.rundir, "w.txt")
        which = self.rng.choice(["icr", "icr", "quality", "grasp"])
        if which == "icr":
            argv = [self.cli, "icr", "--mesh", path, *opts, "--contacts", contacts, "--mu", "1/2", "--edges", "16",
                    "--alpha", "1/2", "--quiet", "--threads", self.rng.choice(["1", "2"]), "--out", out,
                    "--ply", ply]
        elif which == "quality":
            # The all-rational engine: seconds, so that the signal usually comes during the run.
            argv = [self.cli, "quality", "--mesh", path, *opts, "--contacts", contacts, "--mu", "1/2",
                    "--model", "sfe", "--mu-torsion", "1/10", "--J", "6", "--K", "2", "--arith", "exact", "--json",
                    "--dump-wrenches", w]
        else:
            argv = [self.cli, "grasp", "--mesh", path, *opts, "--fingers", "4", "--mu", "1/2", "--edges", "8",
                    "--restarts", "20", "--iterations", "200", "--json", "--quiet"]
        sig = self.rng.choice([signal.SIGINT, signal.SIGTERM])
        delay = self.rng.uniform(0.0, self.args.cancel_max_delay)
        outputs = [o for o in [(out, "json", None), (ply, "ply", None), (w, "wrenches", None)] if o[0] in argv]
        c = self.run("cancel", f"{which} {name}", argv, {0}, outputs, signal_after=(delay, sig))
        if c is not None and c.code == -sig and delay >= self.args.startup_grace:
            self.tally.fail(f"cancel {which} {name}", f"died of signal {sig} {delay:.2f} s after the start: "
                            "no handler installed?")

    def loop(self, deadline):
        kinds = [(self.good_quality, 5), (self.good_icr, 2), (self.good_grasp, 1), (self.bad, 3), (self.fuzz, 2),
                 (self.cancel, 2)]
        if not self.grasps:
            kinds = [k for k in kinds if k[0] in (self.bad, self.fuzz, self.good_grasp)]
        funcs, weights = zip(*kinds)
        while time.monotonic() < deadline:
            self.rng.choices(funcs, weights)[0]()


def rss_growth(tally, tolerance):
    """Peak RSS of the good runs against the run index (the workload mix does not change with it).

    Returns the table of the commands run at least 4 times (key, runs, first, last, max), the
    ratios later run / first run of the same command over the last quarter of the soak, and a
    list of what grew beyond the tolerance."""
    rows, late_ratios, grew = [], [], []
    last_quarter = tally.runs * 3 // 4
    for key, samples in sorted(tally.rss.items(), key=lambda kv: -len(kv[1])):
        kb = [s[1] for s in samples]
        if len(kb) >= 4:
            rows.append((key, len(kb), kb[0], kb[-1], max(kb)))
        late_ratios += [s[1] / kb[0] for s in samples[1:] if s[0] > last_quarter]
    if len(late_ratios) >= MIN_RSS_SAMPLES and statistics.median(late_ratios) > 1 + tolerance:
        grew.append(f"median peak RSS of the last quarter's runs is {statistics.median(late_ratios):.3f} times that "
                    "of the first run of the same command")
    everything = [s for samples in tally.rss.values() for s in samples]
    early = [kb for i, kb in everything if i <= tally.runs // 4]
    late = [kb for i, kb in everything if i > last_quarter]
    if (min(len(early), len(late)) >= MIN_RSS_SAMPLES
            and statistics.median(late) > statistics.median(early) * (1 + tolerance) + 1024):
        grew.append(f"median peak RSS of the good runs grew from {statistics.median(early):.0f} KiB (first quarter) "
                    f"to {statistics.median(late):.0f} KiB (last quarter)")
    return rows, late_ratios, early, late, grew


# ---------------------------------------------------------------------------------------------
# Python soak (one long-lived process)

def vm_rss_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def python_soak(args, work, rng, tally, deadline, start):
    sys.path.insert(0, os.path.join(args.build, "python"))
    import numpy as np
    import certgrasp as cg

    expected_errors = (cg.InputError, cg.FileError, cg.GeometryError)
    objs, grasps = {}, {}
    for name, path, opts in meshes(args.test_data, args.meshes):
        kw = {"rho": "auto"} if "auto" in opts else {}
        if "--center" in opts:
            kw["center"] = [float(x) for x in opts[opts.index("--center") + 1].split(",")]
        objs[name] = (cg.load_object(path, **kw), path, kw)
    hard4 = cg.hard_finger(mu="1/2", edges=4)
    for name, (obj, _, _) in objs.items():
        r = cg.synthesize(obj, hard4, 4, seed=1, restarts=4, max_iterations=30, verify_local_optimum=False)
        if r.grasps:
            grasps[name] = [int(i) for i in r.grasps[0].contacts]
    print("soak: python: force-closure grasps: " + ", ".join(f"{k} {v}" for k, v in grasps.items()), flush=True)
    if not grasps:
        tally.fail("python setup", "no force-closure grasp on any mesh")
        return {}
    names = sorted(grasps)
    models = {"hard4": hard4, "hard8": cg.hard_finger(mu="1/2", edges=8),
              "sfl4": cg.soft_finger_linear(mu="1/2", mu_torsion="1/10", edges=4)}
    cross = np.zeros((12, 6))
    for i in range(6):
        cross[2 * i, i], cross[2 * i + 1, i] = 1, -1
    broken = os.path.join(work, "broken.off")
    with open(broken, "w") as f:
        f.write("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n")
    answers = {}
    calls = 0

    def same(key, value):
        first = answers.setdefault(key, value)
        if value != first:
            tally.fail(f"python {key}", f"answer {value!r} differs from the first call's {first!r}")
            return False
        return True

    def good():
        name = rng.choice(names)
        obj = objs[name][0]
        which = rng.choice(["quality", "quality", "quality", "float", "wrench", "icr"])
        mname = rng.choice(sorted(models))
        if which == "quality":
            q = cg.grasp_quality(obj, grasps[name], models[mname])
            return same(f"quality {name} {mname}", (q.status, q.quality_squared))
        if which == "float":
            q = cg.grasp_quality(obj, grasps[name], models[mname], arith="float")
            return same(f"float quality {name} {mname}", q.status)
        if which == "wrench":
            w = cg.grasp_wrenches(obj, grasps[name], models[mname])
            q = cg.wrench_quality(w)
            ok = same(f"wrench quality {name} {mname}", (q.status, q.quality_squared))
            return ok and same("cross-polytope", cg.wrench_quality(cross).quality_squared)
        icr = cg.independent_contact_regions(obj, grasps[name], hard4, alpha="1/2", threads=rng.choice([1, 2]))
        return same(f"icr {name}", [list(map(int, r)) for r in icr.regions])

    def bad():
        name = rng.choice(names)
        obj = objs[name][0]
        g = grasps[name]
        cases = [
            lambda: cg.hard_finger(mu="-1"),
            lambda: cg.hard_finger(mu="abc"),
            lambda: cg.hard_finger(mu="1/2", edges=2),
            lambda: cg.wrench_quality(np.zeros((3, 5))),
            lambda: cg.wrench_quality(cross, arith="double"),
            lambda: cg.grasp_quality(obj, [g[0], g[0], g[1]], hard4),
            lambda: cg.grasp_quality(obj, [10 ** 8, 1, 2], hard4),
            lambda: cg.independent_contact_regions(obj, g, hard4),
            lambda: cg.independent_contact_regions(obj, g, hard4, alpha=2),
            lambda: cg.independent_contact_regions(obj, g[:2], hard4, alpha="1/2"),
            lambda: cg.load_object(os.path.join(work, "no-such-mesh.off")),
            lambda: cg.load_object(broken),
            lambda: cg.object_from_arrays(np.eye(3), np.array([[0, 1, 2]])),
            lambda: cg.synthesize(obj, hard4, 1),
        ]
        i = rng.randrange(len(cases))
        try:
            cases[i]()
        except expected_errors as e:
            tally.count("py-bad", type(e).__name__)
            return True
        except Exception as e:  # noqa: BLE001 (anything else is the failure being looked for)
            tally.fail(f"python bad input case {i}", f"{type(e).__name__}: {e}")
            return False
        # Two contacts can be force closure on some meshes; every other case must raise.
        if i == 9:
            tally.count("py-bad", "two contacts accepted")
            return True
        tally.fail(f"python bad input case {i}", "no exception")
        return False

    def fresh_object():
        name = rng.choice(["cube", "box"] if "box" in objs else names)
        _, path, kw = objs[name]
        o = cg.load_object(path, **kw)
        same(f"fresh object {name}", (o.num_points, o.mesh.vertices.shape))
        del o
        tally.count("py-good", "fresh object")
        return True

    def cancel():
        name = rng.choice(names)
        obj = objs[name][0]
        if rng.random() < 0.5:
            seed = rng.randrange(1, 4)
            key = f"synthesize {name} seed {seed}"
            call = lambda: cg.synthesize(obj, hard4, 4, seed=seed, restarts=3, max_iterations=40)
        else:
            key = f"icr {name}"
            call = lambda: cg.independent_contact_regions(obj, grasps[name], models["hard8"], alpha="1/2",
                                                          threads=1)
        label = key.split()[0]
        if key not in baseline:  # the shortest uninterrupted duration, to tell a call stopped early
            t0 = time.monotonic()
            call()
            baseline[key] = time.monotonic() - t0
            tally.count("py-cancel", "baseline (no signal)")
            return True
        delay = rng.uniform(0.0, min(args.cancel_max_delay, baseline[key]))
        fired = threading.Event()

        def fire():
            os.kill(os.getpid(), signal.SIGINT)
            fired.set()

        timer = threading.Timer(delay, fire)
        finished = False
        t0 = time.monotonic()
        try:
            timer.start()
            try:
                call()
                finished = True
            finally:
                timer.cancel()
                timer.join()
            if fired.is_set():
                time.sleep(5)  # the pending KeyboardInterrupt is raised here
                tally.fail(f"python cancel {key}", "SIGINT sent but no KeyboardInterrupt")
                return False
            tally.count("py-cancel", f"{label} finished before the signal")
            baseline[key] = min(baseline[key], time.monotonic() - t0)
        except KeyboardInterrupt:
            # A call that does not look at signals raises KeyboardInterrupt on its way out, after
            # the whole work: at least its shortest uninterrupted duration (the machine's load
            # varies, hence the margin of one half).
            elapsed = time.monotonic() - t0
            if finished:
                tally.count("py-cancel", f"{label} finished, then KeyboardInterrupt")
            elif elapsed < 0.5 * baseline[key]:
                tally.count("py-cancel", f"{label} interrupted")
                interrupted_latency.append(elapsed - delay)
            else:
                tally.count("py-cancel", f"{label} KeyboardInterrupt at its end")
                baseline[key] = min(baseline[key], elapsed)
        return True

    baseline = {}
    interrupted_latency = []
    kinds = [(good, 10), (bad, 4), (fresh_object, 1), (cancel, 1)]
    funcs, weights = zip(*kinds)
    samples = []  # (elapsed s, calls, VmRSS KiB)
    warm_until = start + (deadline - start) / 5
    while time.monotonic() < deadline:
        f = rng.choices(funcs, weights)[0]
        try:
            ok = f()
        except expected_errors as e:
            tally.fail(f"python {f.__name__}", f"unexpected {type(e).__name__}: {e}")
            ok = False
        except KeyboardInterrupt:
            tally.fail(f"python {f.__name__}", "stray KeyboardInterrupt")
            ok = False
        if f is good:
            tally.count("py-good", "ok" if ok else "FAILED")
        calls += 1
        tally.runs = calls
        if calls % args.sample_every == 0:
            samples.append((time.monotonic() - start, calls, vm_rss_kb()))
    samples.append((time.monotonic() - start, calls, vm_rss_kb()))
    after = [s for s in samples if s[0] >= warm_until - start]
    result = {"samples": samples, "latency": interrupted_latency}
    if len(after) >= 2:
        first, last = after[0], after[-1]
        growth_mb = (last[2] - first[2]) / 1024
        result.update(first=first, last=last, growth_mb=growth_mb, peak_kb=max(s[2] for s in samples))
        if growth_mb > args.rss_tolerance_mb:
            tally.fail("python RSS", f"grew by {growth_mb:.1f} MB after the warm-up (from {first[2]} KiB at call "
                       f"{first[1]} to {last[2]} KiB at call {last[1]}), tolerance {args.rss_tolerance_mb} MB")
    else:
        tally.fail("python RSS", "too few samples after the warm-up: run longer or sample more often")
    return result


# ---------------------------------------------------------------------------------------------

def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.path.join(SOURCE_DIR, "build"), help="build directory (default: build)")
    p.add_argument("--test-data", help="real meshes (default: BUILD/test-data)")
    p.add_argument("--mode", choices=["cli", "python", "both"], default="both")
    p.add_argument("--duration", type=float, default=300, help="seconds per mode (default 300)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--timeout", type=float, default=600, help="seconds before a child counts as hung")
    p.add_argument("--cancel-max-delay", type=float, default=2.0,
                   help="cancelled runs get their signal after a uniform delay in [0, this] s")
    p.add_argument("--meshes", type=lambda v: v.split(","),
                   help="only these meshes, e.g. cube,box (default: box, cylinder, ellipsoid, cube, elephant, "
                        "fandisk, elephant-with-holes)")
    p.add_argument("--startup-grace", type=float, default=1.0,
                   help="cli: a cancelled child may die of the signal (no handler yet) only this soon after its start")
    p.add_argument("--wrap", type=shlex.split, default=[],
                   help="cli: command prefix of every child, e.g. 'valgrind --leak-check=full "
                        "--errors-for-leak-kinds=definite' (its error summary is checked)")
    p.add_argument("--sample-every", type=int, default=25, help="python: VmRSS sample every N calls")
    p.add_argument("--rss-tolerance-mb", type=float, default=16, help="python: allowed VmRSS growth after warm-up")
    p.add_argument("--cli-rss-tolerance", type=float, default=0.10,
                   help="cli: allowed relative growth (plus 1 MiB) of a command's median peak RSS")
    args = p.parse_args()
    args.build = os.path.abspath(args.build)
    args.test_data = os.path.abspath(args.test_data or os.path.join(args.build, "test-data"))
    if not os.access(os.path.join(args.build, "certgrasp"), os.X_OK):
        p.error(f"{args.build}/certgrasp is not built")

    rng = random.Random(args.seed)
    ok = True
    work = tempfile.mkdtemp(prefix="certgrasp-soak-")
    try:
        if args.mode in ("cli", "both"):
            tally = Tally()
            start = time.monotonic()
            os.makedirs(work + "/cli")
            soak = CliSoak(args, work + "/cli", rng, tally)
            soak.setup()
            soak.loop(start + args.duration)
            elapsed = time.monotonic() - start
            tally.report(f"cli soak, {elapsed:.0f} s, seed {args.seed}, {args.build}")
            rows, ratios, early, late, grew = rss_growth(tally, args.cli_rss_tolerance)
            print("  peak RSS (KiB) of the commands run most often: runs, first run -> last run, max")
            for key, n, first, last, top in rows[:12]:
                print(f"    {key:36} {n:4}  {first:7} -> {last:7}  max {top}")
            if early and late:
                print(f"  peak RSS of the good runs, median: {statistics.median(early):.0f} KiB in the first quarter "
                      f"of the soak, {statistics.median(late):.0f} KiB in the last (range {min(early + late)} .. "
                      f"{max(early + late)} KiB)"
                      + (" (too few runs to judge)" if min(len(early), len(late)) < MIN_RSS_SAMPLES else ""))
            if ratios:
                print(f"  last quarter, peak RSS / first run of the same command: median {statistics.median(ratios):.3f}, "
                      f"max {max(ratios):.3f} ({len(ratios)} runs)")
            for g in grew:
                tally.fail("cli RSS", g)
            print(f"  failures: {len(tally.failures)}")
            ok = ok and not tally.failures
        if args.mode in ("python", "both"):
            if not os.path.isdir(os.path.join(args.build, "python", "certgrasp")):
                print(f"soak: {args.build}/python/certgrasp missing (module not built): python soak skipped",
                      file=sys.stderr)
                ok = ok and args.mode == "both"
            else:
                tally = Tally()
                start = time.monotonic()
                os.makedirs(work + "/python")
                r = python_soak(args, work + "/python", rng, tally, start + args.duration, start)
                elapsed = time.monotonic() - start
                tally.report(f"python soak, {elapsed:.0f} s, seed {args.seed}, one process, {tally.runs} calls")
                if "first" in r:
                    print(f"  VmRSS after warm-up: {r['first'][2]} KiB at call {r['first'][1]} -> {r['last'][2]} KiB "
                          f"at call {r['last'][1]} ({r['growth_mb']:+.1f} MB; tolerance {args.rss_tolerance_mb} "
                          f"MB); peak {r['peak_kb']} KiB; {len(r['samples'])} samples")
                if r.get("latency"):
                    print(f"  interrupted calls: KeyboardInterrupt {statistics.median(r['latency']):.3f} s "
                          f"(median; max {max(r['latency']):.3f} s) after the signal")
                print(f"  failures: {len(tally.failures)}")
                ok = ok and not tally.failures
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
