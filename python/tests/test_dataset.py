"""Tests of certgrasp.dataset (python -m certgrasp.dataset) on Dask distributed.

Real meshes from CGAL's demo data (scripts/fetch_test_data.sh, in $CERTGRASP_TEST_DATA_DIR) plus
one open mesh from the same data (mushroom.off), on a LocalCluster of 2 worker processes:
  - the files equal a serial labelling row for row, and sampled rows equal single
    grasp_quality calls (the independent path);
  - a worker process killed (SIGKILL, by its pid) in the middle of the run: every object is
    still labelled once, with the same rows;
  - a second run skips what the first finished and labels only the rest.
Exits 77 (skipped) when Debian's python3-distributed is missing.
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import unittest
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("CERTGRASP_SOURCE_DIR", os.path.join(HERE, "..", ".."))
PYTHON_DIR = os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(SOURCE_DIR, "build", "python"))
DATA_DIR = os.environ.get("CERTGRASP_TEST_DATA_DIR", os.path.join(SOURCE_DIR, "build", "test-data"))
sys.path.insert(0, PYTHON_DIR)

try:
    import distributed  # noqa: F401
except ImportError as e:  # pragma: no cover - depends on the machine
    print(f"skipped: {e} (Debian python3-distributed)")
    sys.exit(77)

import numpy as np  # noqa: E402

import certgrasp  # noqa: E402
from certgrasp import dataset  # noqa: E402

REAL = ["anchor.off", "couplingdown.off", "joint.off", "spool.off", "elephant.off", "fandisk.off"]
BROKEN = "mushroom.off"  # open: 64 boundary edges


def meshes(names):
    missing = [n for n in names if not os.path.exists(os.path.join(DATA_DIR, n))]
    if missing:
        subprocess.run(["sh", os.path.join(SOURCE_DIR, "scripts", "fetch_test_data.sh"), DATA_DIR], check=True)
    return [os.path.join(DATA_DIR, n) for n in names]


def read_rows(out, stem):
    with open(os.path.join(out, stem + ".jsonl")) as f:
        return [json.loads(line) for line in f]


class DatasetTest(unittest.TestCase):
    SETTINGS = dataset.default_settings(grasps_per_object=40, seed=7)

    @classmethod
    def setUpClass(cls):
        cls.files = meshes(REAL + [BROKEN])
        # The serial reference: each object labelled in this process, no Dask.
        cls.serial = {os.path.splitext(os.path.basename(f))[0]: dataset.label_object(f, cls.SETTINGS) for f in cls.files}

    def check_output(self, out, manifest):
        self.assertEqual(set(manifest["objects"]), set(self.serial))
        for stem, ref in self.serial.items():
            entry = manifest["objects"][stem]
            self.assertEqual(entry["state"], ref["state"], stem)
            if ref["state"] == "failed":
                self.assertIn("open", entry["reason"])
                self.assertFalse(os.path.exists(os.path.join(out, stem + ".jsonl")))
                continue
            self.assertEqual(read_rows(out, stem), ref["rows"], stem)
        with open(os.path.join(out, "manifest.json")) as f:
            self.assertEqual(json.load(f)["objects"].keys(), manifest["objects"].keys())

    def test_two_workers_equal_the_serial_run_and_single_calls(self):
        with tempfile.TemporaryDirectory() as out:
            manifest = dataset.label_dataset(self.files, out, self.SETTINGS, workers=2)
            self.check_output(out, manifest)
            self.assertEqual(manifest["versions"]["certgrasp"], certgrasp.__version__)
            # Independent path: single grasp_quality calls on a few rows of each object.
            model = certgrasp.hard_finger("1/2", edges=8)
            for f in self.files[:3]:
                obj = certgrasp.load_object(f)
                stem = os.path.splitext(os.path.basename(f))[0]
                rows = read_rows(out, stem)
                self.assertEqual(len(rows), 40)
                self.assertTrue(all(len(set(r["contacts"])) == 4 for r in rows))
                for r in rows[:4]:
                    q = certgrasp.grasp_quality(obj, r["contacts"], model)
                    self.assertEqual(r["status"], q.status)
                    self.assertEqual(Fraction(r["quality_squared"]), q.quality_squared)
                    self.assertEqual(r["certifies"], q.certifies)
                    qf = certgrasp.grasp_quality(obj, r["contacts"], model, "float")
                    self.assertEqual(r["quality_float"], qf.quality)

    def test_a_killed_worker_loses_and_duplicates_nothing(self):
        from distributed import Client, LocalCluster
        settings = dataset.default_settings(grasps_per_object=40, seed=7)
        scratch = tempfile.TemporaryDirectory(prefix="certgrasp-dask-test-")
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                               local_directory=scratch.name)
        killed = []
        try:
            with Client(cluster) as client:
                pids = list(client.run(os.getpid).values())

                def kill_one(done, total, stem, state):
                    # After the first object both workers are busy with the next ones.
                    if not killed:
                        os.kill(pids[0], signal.SIGKILL)
                        killed.append(pids[0])

                with tempfile.TemporaryDirectory() as out:
                    manifest = dataset.label_dataset(self.files, out, settings,
                                                     scheduler=cluster.scheduler_address, progress=kill_one)
                    self.check_output(out, manifest)
                new_pids = list(client.run(os.getpid).values())
        finally:
            cluster.close()
            scratch.cleanup()
        self.assertEqual(len(killed), 1)
        self.assertNotIn(killed[0], new_pids, "the worker was killed and replaced")

    def test_a_second_run_resumes_where_the_first_stopped(self):
        with tempfile.TemporaryDirectory() as out:
            first = dataset.label_dataset(self.files[:3], out, self.SETTINGS, workers=2)
            self.assertEqual(first["skipped"], 0)
            stamps = {s: os.stat(os.path.join(out, s + ".jsonl")).st_mtime_ns for s in first["objects"]}
            # A file lost after the first run: its object is labelled again.
            lost = sorted(stamps)[0]
            os.remove(os.path.join(out, lost + ".jsonl"))
            second = dataset.label_dataset(self.files, out, self.SETTINGS, workers=2)
            self.assertEqual(second["skipped"], 2)
            for s, t in stamps.items():
                if s != lost:
                    self.assertEqual(os.stat(os.path.join(out, s + ".jsonl")).st_mtime_ns, t, s)
            self.check_output(out, second)
            with self.assertRaises(dataset.DatasetError):  # another run's folder
                dataset.label_dataset(self.files, out, dataset.default_settings(grasps_per_object=41), workers=1)

    def test_command_line(self):
        env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
        with tempfile.TemporaryDirectory() as out:
            args = [sys.executable, "-m", "certgrasp.dataset", *self.files[:2], self.files[-1], "--out", out,
                    "--grasps-per-object", "10", "--workers", "1", "--icr-best", "1"]
            p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 3, p.stderr)  # the open mesh failed, the others are done
            self.assertIn("2 objects done, 1 failed", p.stderr)
            rows = read_rows(out, os.path.splitext(os.path.basename(self.files[0]))[0])
            self.assertEqual(len(rows), 10)
            with_icr = [r for r in rows if "icr" in r]
            self.assertLessEqual(len(with_icr), 1)
            for r in with_icr:
                self.assertEqual(r["status"], "interior")
                self.assertEqual(len(r["icr"]["region_sizes"]), 4)
            p = subprocess.run([sys.executable, "-m", "certgrasp.dataset", os.path.join(out, "none"), "--out", out],
                               capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("no such file", p.stderr)
            p = subprocess.run([sys.executable, "-m", "certgrasp.dataset", self.files[0], "--out", out, "--model", "sfl"],
                               capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("mu-torsion", p.stderr)

    def test_grasps_depend_on_the_seed_and_the_stem_only(self):
        usable = np.ones(100, bool)
        a = dataset.sample_grasps(usable, "x", self.SETTINGS)
        self.assertEqual(a, dataset.sample_grasps(usable, "x", self.SETTINGS))
        self.assertNotEqual(a, dataset.sample_grasps(usable, "y", self.SETTINGS))
        self.assertNotEqual(a, dataset.sample_grasps(usable, "x", dataset.default_settings(grasps_per_object=40,
                                                                                                seed=8)))


if __name__ == "__main__":
    unittest.main()
