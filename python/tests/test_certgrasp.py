"""Tests of the Python module certgrasp (plain unittest; run by CTest as `python_bindings`).

Environment (set by python/CMakeLists.txt; defaults for a run by hand from a checkout with ./build):
  CERTGRASP_PYTHON_DIR  directory holding the built package certgrasp/ (build/python)
  CERTGRASP_CLI         the build's certgrasp executable, used as the reference
  CERTGRASP_SOURCE_DIR  the source tree (data/, python/README.md)
"""

import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
from fractions import Fraction

SOURCE_DIR = os.environ.get(
    "CERTGRASP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
PYTHON_DIR = os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(SOURCE_DIR, "build", "python"))
CLI = os.environ.get("CERTGRASP_CLI", os.path.join(SOURCE_DIR, "build", "certgrasp"))
sys.path.insert(0, PYTHON_DIR)

import numpy as np  # noqa: E402

import certgrasp  # noqa: E402

BOX = os.path.join(SOURCE_DIR, "data", "box.off")
CROSS = os.path.join(SOURCE_DIR, "data", "cross_polytope.txt")
CLOUD = os.path.join(SOURCE_DIR, "data", "sphere_cloud.xyz")
GRASP = [2140, 2212, 2408, 2646]
# Seven frictionless contacts on the box, force closure (tests/quality/frictionless_test.cpp checks it
# against the brute-force oracle).
FRICTIONLESS_GRASP = [2074, 2190, 2312, 2640, 259, 1691, 2479]


def cross_polytope():
    w = np.zeros((12, 6))
    for i in range(6):
        w[2 * i, i] = 1
        w[2 * i + 1, i] = -1
    return w


def run_cli(*args):
    """Runs the build's CLI; returns stdout (raises with stderr on failure)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=SOURCE_DIR, timeout=300)
    if p.returncode != 0:
        raise AssertionError(f"certgrasp {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p.stdout


def cli_icr(*args):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "result.json")
        run_cli("icr", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)), "--quiet", "--out", out, *args)
        with open(out) as f:
            return json.load(f)


def regions_as_lists(regions):
    return [list(map(int, r)) for r in regions]


class Box:
    """One box object and model, shared by the tests (building the object is the slow part)."""
    _obj = None

    @classmethod
    def obj(cls):
        if cls._obj is None:
            cls._obj = certgrasp.load_object(BOX)
        return cls._obj


class WrenchQualityTest(unittest.TestCase):
    def test_cross_polytope_array_is_one_sixth_exactly(self):
        q = certgrasp.wrench_quality(cross_polytope())
        self.assertEqual(q.status, "interior")
        self.assertTrue(q.force_closure)
        self.assertEqual(q.rank, 6)
        self.assertEqual(q.facets, 64)
        self.assertIsInstance(q.quality_squared, Fraction)
        self.assertEqual(q.quality_squared, Fraction(1, 6))
        self.assertAlmostEqual(q.quality, 6 ** -0.5, places=15)

    def test_cross_polytope_file_and_exact_rows(self):
        w = certgrasp.read_wrenches(CROSS)
        self.assertEqual(len(w), 12)
        self.assertEqual(certgrasp.wrench_quality(w).quality_squared, Fraction(1, 6))
        # Exact input: rows of strings and fractions; scaling by 1/3 scales Q^2 by 1/9.
        rows = [[str(Fraction(int(x), 3)) for x in r] for r in cross_polytope()]
        self.assertEqual(certgrasp.wrench_quality(rows).quality_squared, Fraction(1, 54))
        rows = [[Fraction(int(x), 3) for x in r] for r in cross_polytope()]
        self.assertEqual(certgrasp.wrench_quality(rows).quality_squared, Fraction(1, 54))
        self.assertEqual(certgrasp.Wrenches(rows).exact()[0][0], Fraction(1, 3))

    def test_float_mode(self):
        q = certgrasp.wrench_quality(cross_polytope(), arith="float")
        self.assertEqual(q.arithmetic, "float")
        self.assertTrue(q.force_closure)
        self.assertIsInstance(q.quality_squared, float)
        self.assertAlmostEqual(q.quality, 6 ** -0.5, places=12)

    def test_boundary_wrenches_match_cli(self):
        path = os.path.join(SOURCE_DIR, "data", "boundary_wrenches.txt")
        cli = json.loads(run_cli("quality", "--wrenches", path, "--json"))
        q = certgrasp.wrench_quality(certgrasp.read_wrenches(path))
        self.assertEqual(q.status, cli["status"])
        self.assertEqual(q.force_closure, cli["force_closure"])
        c = certgrasp.cross_check(certgrasp.read_wrenches(path))
        self.assertEqual(c.exact.status, cli["status"])
        self.assertIsInstance(c.disagreements, list)

    def test_degenerate(self):
        q = certgrasp.wrench_quality(cross_polytope()[:10])
        self.assertEqual(q.status, "degenerate")
        self.assertEqual(q.rank, 5)
        self.assertFalse(q)


class GraspTest(unittest.TestCase):
    def test_what_a_result_certifies_matches_cli(self):
        # Outer interior with 4 edges proves nothing; the sandwich with 32 edges proves the
        # grasp is NOT force closure (its outer hull misses the origin).
        grasp = [59, 1151, 1022]
        coarse = certgrasp.grasp_quality(Box.obj(), grasp, certgrasp.hard_finger(mu="1/5", edges=4),
                                         linearisation="outer")
        self.assertEqual(coarse.status, "interior")
        self.assertEqual(coarse.certifies, "nothing")
        self.assertFalse(coarse.force_closure)
        fine = certgrasp.grasp_quality(Box.obj(), grasp, certgrasp.hard_finger(mu="1/5", edges=32),
                                       linearisation="sandwich")
        self.assertEqual(fine.certifies, "not_force_closure")
        self.assertEqual(fine.quality_upper_squared, 0)
        cli = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, grasp)),
                                 "--mu", "1/5", "--edges", "32", "--linearisation", "sandwich", "--json"))
        self.assertEqual(cli["certifies"], fine.certifies)
        self.assertIs(cli["force_closure"], False)
        self.assertEqual(Fraction(cli["quality_lower_squared"]), fine.quality_lower_squared)
        good = certgrasp.grasp_quality(Box.obj(), GRASP, certgrasp.hard_finger(mu="1/2", edges=8),
                                       linearisation="sandwich")
        self.assertEqual(good.certifies, "force_closure")
        self.assertLessEqual(good.quality_lower_squared, good.quality_upper_squared)
        self.assertEqual(good.arithmetic, "filtered")
        self.assertEqual(certgrasp.grasp_quality(Box.obj(), GRASP, certgrasp.hard_finger(mu="1/2"),
                                                 arith="float").certifies, "nothing")

    def test_normal_uncertainty_uses_the_scaled_minimal_model(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        q = certgrasp.grasp_quality(Box.obj(), GRASP, model, normal_uncertainty=10)
        self.assertEqual(q.certifies, "force_closure")
        self.assertLess(q.force_scale, 1)
        self.assertAlmostEqual(1 / float(q.force_scale), 1.0365, places=4)
        cli = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)),
                                 "--mu", "1/2", "--normal-uncertainty", "10", "--json"))
        self.assertEqual(Fraction(cli["quality_squared"]), q.quality_squared)
        self.assertEqual(Fraction(cli["uncertainty"]["force_scale"]), q.force_scale)
        soft = certgrasp.grasp_quality(Box.obj(), GRASP, certgrasp.soft_finger_linear(mu="1/2", mu_torsion="1/10", edges=6),
                                       normal_uncertainty=3)
        self.assertTrue(soft.torsion_dropped)

    def test_box_grasp_matches_cli_exactly(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        q = certgrasp.grasp_quality(Box.obj(), GRASP, model)
        self.assertTrue(q.force_closure)
        self.assertEqual(q.status, "interior")
        cli = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)),
                                 "--model", "hard", "--mu", "1/2", "--edges", "8", "--json"))
        self.assertIsInstance(q.quality_squared, Fraction)
        self.assertEqual(q.quality_squared, Fraction(cli["quality_squared"]))
        self.assertEqual(q.quality, cli["quality"])
        self.assertEqual(q.facets, cli["facets"])
        self.assertEqual(q.rank, cli["rank"])
        self.assertEqual(q.mu_effective, Fraction(cli["mu_effective"]))
        self.assertEqual(Box.obj().center, tuple(Fraction(c) for c in cli["center"]))

    def test_closest_plane_is_at_distance_q_and_the_same_in_both_certified_modes(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        planes = []
        for arith in ("filtered", "exact"):
            q = certgrasp.grasp_quality(Box.obj(), GRASP, model, arith=arith)
            normal, offset = q.closest_plane
            self.assertTrue(all(isinstance(x, Fraction) and x.denominator == 1 for x in normal))
            self.assertEqual(offset * offset / sum(a * a for a in normal), q.quality_squared)
            self.assertEqual(q.closest_facet, -1)  # no hull is returned
            planes.append(q.closest_plane)
        self.assertEqual(planes[0], planes[1])
        outside = certgrasp.grasp_quality(Box.obj(), GRASP[:2], model)
        self.assertIsNone(outside.closest_plane)

    def test_box_grasp_float_matches_cli(self):
        model = certgrasp.hard_finger(mu="1/2")
        q = certgrasp.grasp_quality(Box.obj(), GRASP, model, arith="float")
        cli = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)),
                                 "--mu", "1/2", "--arith", "float", "--json"))
        self.assertEqual(q.status, cli["status"])
        self.assertEqual(q.quality, cli["quality"])

    def test_soft_finger_matches_cli(self):
        model = certgrasp.soft_finger_elliptic(mu="0.5", mu_torsion="0.2", J=6, K=2)
        self.assertEqual(model, model)  # a plain object
        self.assertEqual(model.primitives_per_contact, (2 * 2 - 1) * 6 + 2)
        q = certgrasp.grasp_quality(Box.obj(), GRASP, model)
        cli = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)),
                                 "--model", "sfe", "--mu", "0.5", "--mu-torsion", "0.2", "--J", "6", "--K", "2",
                                 "--json"))
        self.assertEqual(q.quality_squared, Fraction(cli["quality_squared"]))
        sfl = certgrasp.contact_model("sfl", mu="1/2", mu_torsion="1/5", edges=6)
        self.assertEqual((sfl.type, sfl.mu, sfl.mu_torsion, sfl.edges), ("sfl", Fraction(1, 2), Fraction(1, 5), 6))

    def test_numbers_in_and_out(self):
        for mu in ("1/2", "0.5", Fraction(1, 2), 0.5):
            self.assertEqual(certgrasp.hard_finger(mu).mu, Fraction(1, 2))
        self.assertEqual(certgrasp.hard_finger("0.3").mu, Fraction(3, 10))
        self.assertEqual(certgrasp.hard_finger(0.3).mu, Fraction(0.3))  # the double, exactly
        self.assertEqual(certgrasp.hard_finger(2).mu, 2)
        self.assertEqual(certgrasp.hard_finger(np.float64(0.25)).mu, Fraction(1, 4))

    def test_object_from_arrays_equals_file(self):
        mesh = certgrasp.read_mesh(BOX)
        V, F = mesh.vertices, mesh.faces
        self.assertEqual(V.shape, (mesh.num_vertices, 3))
        self.assertEqual(V.dtype, np.float64)
        self.assertEqual(F.shape, (mesh.num_faces, 3))
        obj = certgrasp.object_from_arrays(V, F.astype(np.int32))
        self.assertEqual(obj.num_points, Box.obj().num_points)
        self.assertEqual(obj.center, Box.obj().center)
        np.testing.assert_array_equal(obj.points, Box.obj().points)
        model = certgrasp.hard_finger("1/2")
        self.assertEqual(certgrasp.grasp_quality(obj, GRASP, model).quality_squared,
                         certgrasp.grasp_quality(Box.obj(), GRASP, model).quality_squared)
        # Same mesh, given as Python lists and as a Mesh.
        obj2 = certgrasp.GraspObject(certgrasp.Mesh(V.tolist(), F.tolist()), rho="auto")
        self.assertEqual(obj2.num_points, obj.num_points)
        self.assertGreater(obj2.rho, 0)

    def test_polygon_faces_are_split_and_mapped(self):
        # A unit cube of six quads: twelve triangles, two per quad, each of its quad's corners.
        quads = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
        corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
        text = "OFF\n8 6 0\n" + "".join("%d %d %d\n" % c for c in corners)
        text += "".join("4 " + " ".join(map(str, q)) + "\n" for q in quads)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "quads.off")
            with open(path, "w") as f:
                f.write(text)
            mesh = certgrasp.read_mesh(path)
        self.assertEqual(mesh.num_faces, 12)
        self.assertEqual(sorted(mesh.source_faces), sorted(list(range(6)) * 2))
        for tri, src in zip(mesh.faces.tolist(), mesh.source_faces):
            self.assertTrue(set(tri) <= set(quads[src]))
        self.assertTrue(any("polygons" in n for n in mesh.notes))
        obj = certgrasp.GraspObject(mesh)
        self.assertEqual(obj.center, (Fraction(1, 2),) * 3)

    def test_object_accessors(self):
        obj = Box.obj()
        self.assertEqual(obj.point_kind, "faces")
        self.assertEqual(obj.points.shape, (obj.num_points, 3))
        self.assertEqual(obj.normals.shape, (obj.num_points, 3))
        self.assertTrue(obj.exact_normals)
        self.assertEqual(obj.rho, 1)
        p, n = obj.exact_point(GRASP[0])
        self.assertTrue(all(isinstance(x, Fraction) for x in p + n))
        nb = obj.neighbours(GRASP[0])
        self.assertEqual(nb.dtype, np.int64)
        self.assertEqual(len(nb), 3)
        v = certgrasp.load_object(BOX, points="vertices")
        self.assertEqual(v.point_kind, "vertices")
        self.assertFalse(v.exact_normals)

    def test_wrenches_of_a_grasp(self):
        model = certgrasp.hard_finger("1/2", edges=8)
        w = certgrasp.grasp_wrenches(Box.obj(), GRASP, model)
        self.assertEqual(w.array.shape, (32, 6))
        np.testing.assert_array_equal(w.contact_of, np.repeat(np.arange(4), 8))
        self.assertEqual(w.num_contacts, 4)
        self.assertEqual(certgrasp.wrench_quality(w).quality_squared,
                         certgrasp.grasp_quality(Box.obj(), GRASP, model).quality_squared)
        self.assertTrue(certgrasp.cross_check(w).agree)

    def test_point_cloud(self):
        cloud = certgrasp.load_cloud(CLOUD, neighbours=8)
        self.assertEqual(cloud.point_kind, "cloud")
        self.assertEqual(cloud.num_points, 2000)
        self.assertFalse(cloud.exact_normals)
        obj = certgrasp.object_from_cloud(cloud.points, -cloud.normals, orientation="outward")
        self.assertEqual(obj.num_points, 2000)


class ContactQualityTest(unittest.TestCase):
    """contact_quality: a grasp as points and normals, without indices (Dex-Net's convention)."""

    def test_points_and_normals(self):
        obj = Box.obj()
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        P = np.array([obj.points[i] for i in GRASP])
        N = np.array([obj.normals[i] for i in GRASP])
        frame = dict(center=obj.center, rho=obj.rho)
        # Float mode: the same doubles as the object's float points, so the same answer exactly.
        a = certgrasp.grasp_quality(obj, GRASP, model, "float")
        b = certgrasp.contact_quality(P, N, model, "float", **frame)
        self.assertEqual((b.status, b.quality), (a.status, a.quality))
        # Certified: the rounded points are another grasp, but as close: the same status.
        c = certgrasp.contact_quality(P, N, model, **frame)
        self.assertEqual(c.status, certgrasp.grasp_quality(obj, GRASP, model).status)
        self.assertEqual(c.certifies, "force_closure")
        self.assertIsInstance(c.quality_squared, Fraction)
        d = certgrasp.contact_quality(P, -3 * N, model, normals_point="outward", **frame)
        self.assertEqual(d.quality_squared, c.quality_squared)
        for bad in (dict(points=P[:, :2], normals=N), dict(points=P, normals=N[:3]),
                    dict(points=P.astype(object), normals=N), dict(points=P, normals=0 * N)):
            with self.assertRaises(ValueError):
                certgrasp.contact_quality(bad["points"], bad["normals"], model, **frame)
        with self.assertRaises(ValueError):
            certgrasp.contact_quality(P, N, model, normals_point="sideways", **frame)

    def test_object_from_any_mesh_object(self):
        # Duck typing as trimesh (.vertices, .faces) and Open3D (.vertices, .triangles) meshes:
        # the same object as from the arrays.
        class Trimesh:
            pass

        class Open3DMesh:
            pass

        V = np.array(Box.obj().mesh.vertices)
        F = np.array(Box.obj().mesh.faces)
        t, o = Trimesh(), Open3DMesh()
        t.vertices, t.faces = V, F
        o.vertices, o.triangles = V.tolist(), F.tolist()
        ref = certgrasp.object_from_arrays(V, F)
        model = certgrasp.hard_finger(mu="1/2")
        for m in (t, o):
            obj = certgrasp.object_from_mesh(m)
            self.assertEqual(obj.num_points, ref.num_points)
            self.assertEqual(certgrasp.grasp_quality(obj, GRASP, model).quality_squared,
                             certgrasp.grasp_quality(ref, GRASP, model).quality_squared)
        with self.assertRaises(ValueError):
            certgrasp.object_from_mesh(object())

    def test_nearest_points_give_indices_for_positions(self):
        # A face's own centroid is on that face; a point far above the box maps to a top face
        # (its inward normal points down); bad shapes are refused.
        obj = Box.obj()
        idx = certgrasp.nearest_points(obj, obj.points[GRASP])
        self.assertEqual(list(map(int, idx)), GRASP)
        self.assertEqual(idx.dtype, np.int64)
        top = int(certgrasp.nearest_points(obj, [[0.0, 0.0, 10.0]])[0])
        self.assertLess(obj.normals[top][2], 0)
        with self.assertRaises(ValueError):
            certgrasp.nearest_points(obj, [0.0, 0.0, 1.0])


class ApiTest(unittest.TestCase):
    """The package as a Python user inspects it: signatures and docstrings."""

    def test_every_function_has_a_signature(self):
        import inspect
        import types

        for name in certgrasp.__all__:
            if isinstance(getattr(certgrasp._certgrasp, name), types.BuiltinFunctionType):
                with self.subTest(name=name):
                    sig = inspect.signature(getattr(certgrasp, name))
                    self.assertTrue(getattr(certgrasp, name).__doc__)
                    self.assertIsInstance(sig, inspect.Signature)
        sig = inspect.signature(certgrasp.grasp_quality_batch)
        self.assertEqual(list(sig.parameters)[:4], ["object", "contacts", "model", "arith"])
        self.assertEqual(sig.parameters["arith"].default, "filtered")
        self.assertEqual(sig.parameters["threads"].kind, inspect.Parameter.KEYWORD_ONLY)
        self.assertEqual(inspect.signature(certgrasp.contact_quality).parameters["center"].default, (0, 0, 0))

    def test_stubs_cover_every_name_and_type_check(self):
        # The stubs the build makes (python/make_stubs.py: mypy's stubgen plus the keyword-only
        # signatures) cover every public name of the extension and every public member of its
        # classes, and mypy accepts them.
        import ast
        import importlib.util

        package = os.path.dirname(certgrasp._certgrasp.__file__)
        stub = os.path.join(package, "_certgrasp.pyi")
        if not os.path.exists(stub):
            if importlib.util.find_spec("mypy") is not None:
                self.fail("mypy is installed but the build made no stubs: " + stub)
            self.skipTest("no mypy (Debian python3-mypy): the package was built without stubs")
        self.assertTrue(os.path.exists(os.path.join(package, "py.typed")))
        with open(stub) as f:
            text = f.read()
        self.assertNotIn("(*args, **kwargs) -> Any", text)
        top = {}
        for node in ast.parse(text).body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                top[node.name] = node
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                top[node.target.id] = node
            elif isinstance(node, ast.Assign):
                top.update({t.id: node for t in node.targets if isinstance(t, ast.Name)})
        m = certgrasp._certgrasp
        for name in (n for n in dir(m) if not n.startswith("_")):
            with self.subTest(name=name):
                self.assertIn(name, top)
                value = getattr(m, name)
                if isinstance(value, type) and isinstance(top[name], ast.ClassDef):
                    members = set()
                    for b in top[name].body:
                        if isinstance(b, (ast.FunctionDef, ast.ClassDef)):
                            members.add(b.name)
                        elif isinstance(b, ast.AnnAssign) and isinstance(b.target, ast.Name):
                            members.add(b.target.id)
                        elif isinstance(b, ast.Assign):
                            members |= {t.id for t in b.targets if isinstance(t, ast.Name)}
                    for member in (k for k in vars(value) if not k.startswith("_")):
                        self.assertIn(member, members, f"{name}.{member}")
        from mypy import api

        out, err, code = api.run(["--no-incremental", "--cache-dir=" + os.devnull, os.path.join(package, "_certgrasp.pyi"),
                                  os.path.join(package, "__init__.pyi"), os.path.join(package, "render.pyi"),
                                  os.path.join(package, "dataset.pyi")])
        self.assertEqual(code, 0, out + err)

    def test_docstrings_name_python_types_only(self):
        # A C++ type name (certgrasp::...) in a signature means a binding used a type before its
        # class was registered.
        m = certgrasp._certgrasp
        for name in dir(m):
            value = getattr(m, name)
            members = [value] + ([getattr(value, k) for k in dir(value)] if isinstance(value, type) else [])
            for v in members:
                self.assertNotIn("::", getattr(v, "__doc__", "") or "", name)


class CliJsonTest(unittest.TestCase):
    """Every field the quality JSON of the CLI and the Python Quality both have says the same."""

    # Wall times differ between two runs; every other shared field must be equal.
    TIMES = {"seconds", "seconds_hull", "seconds_growing"}

    def assert_same_value(self, cli, py, where):
        if isinstance(cli, dict) and not isinstance(py, dict):
            self.assert_same_fields(cli, py, where, minimum=1)  # a nested result object
        elif isinstance(py, Fraction):
            self.assertEqual(Fraction(cli), py, where)
        elif isinstance(py, float):
            self.assertEqual(float(cli), py, where)
        elif isinstance(py, np.ndarray):
            self.assertEqual(cli, py.tolist(), where)
        elif isinstance(py, (list, tuple)) and py and isinstance(py[0], np.ndarray):
            self.assertEqual(cli, [a.tolist() for a in py], where)
        elif isinstance(py, (list, tuple)) and isinstance(cli, list) and len(cli) == len(py) and cli and \
                isinstance(cli[0], dict):
            for k, (c, p) in enumerate(zip(cli, py)):
                self.assert_same_value(c, p, f"{where}[{k}]")
        else:
            self.assertEqual(cli, py, where)

    def assert_same_fields(self, j, q, where, minimum=6, rename=None):
        """Every key of the JSON j that q has as an attribute (or under rename[key]) is equal."""
        rename = rename or {}
        shared = [k for k in j if k not in self.TIMES and hasattr(q, rename.get(k, k))]
        self.assertGreaterEqual(len(shared), minimum, f"{where}: shared {shared}")
        for k in shared:
            with self.subTest(where=where, field=k):
                self.assert_same_value(j[k], getattr(q, rename.get(k, k)), f"{where}.{k}")

    def test_quality_fields_agree(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        for arith in ("filtered", "exact", "float"):
            for lin in ("inner", "outer", "sandwich"):
                if arith == "exact" and lin != "inner":
                    continue  # the slow all-rational engine once is enough
                j = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)), "--mu",
                                       "1/2", "--arith", arith, "--linearisation", lin, "--json"))
                q = certgrasp.grasp_quality(Box.obj(), GRASP, model, arith, linearisation=lin)
                self.assert_same_fields(j, q, f"{arith} {lin}")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "w.txt")
            with open(path, "w") as f:
                f.writelines(" ".join(str(int(x)) for x in row) + "\n" for row in cross_polytope())
            for arith in ("filtered", "float"):
                j = json.loads(run_cli("quality", "--wrenches", path, "--arith", arith, "--json"))
                q = certgrasp.wrench_quality(cross_polytope(), arith)
                self.assert_same_fields(j, q, f"wrenches {arith}")

    def test_frictionless_quality_and_icr_fields_agree(self):
        grasp = FRICTIONLESS_GRASP
        model = certgrasp.frictionless()
        for arith in ("filtered", "float"):
            for lin in ("inner", "sandwich"):
                j = json.loads(run_cli("quality", "--mesh", BOX, "--contacts", ",".join(map(str, grasp)), "--model",
                                       "frictionless", "--arith", arith, "--linearisation", lin, "--json"))
                q = certgrasp.grasp_quality(Box.obj(), grasp, model, arith, linearisation=lin)
                self.assert_same_fields(j, q, f"frictionless {arith} {lin}")
        six = certgrasp.grasp_quality(Box.obj(), grasp[:6], model)
        self.assertEqual((six.status, six.certifies), ("degenerate", "not_force_closure"))
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r.json")
            run_cli("icr", "--mesh", BOX, "--contacts", ",".join(map(str, grasp)), "--model", "frictionless",
                    "--alpha", "1/5", "--normal-uncertainty", "1/2", "--quiet", "--out", out)
            with open(out) as f:
                j = json.load(f)
        icr = certgrasp.independent_contact_regions(Box.obj(), grasp, model, alpha="1/5", theta="1/2")
        self.assert_same_fields(j, icr, "frictionless icr", minimum=10)
        self.assertEqual(icr.regions_kind, "minimal")
        self.assertTrue(icr.minimal.certified)
        self.assertIsNone(icr.maximal)
        with self.assertRaises(certgrasp.InputError) as e:
            certgrasp.synthesize(Box.obj(), model, 6)
        self.assertEqual(e.exception.field, "fingers")

    def test_icr_fields_agree(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        region_set_names = {"position_uncertainty": "dp"}
        for arith, extra in (("filtered", {}), ("exact", {}), ("float", {}), ("filtered", {"kappa": "2"}),
                             ("filtered", {"theta": "5"})):
            where = f"icr {arith} {extra}"
            args = ["--arith", arith, "--alpha", "1/2", "--mu", "1/2"]
            args += [a for k, v in extra.items() for a in ({"kappa": "--kappa", "theta": "--normal-uncertainty"}[k], v)]
            j = cli_icr(*args)
            icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", arith=arith, **extra)
            self.assertEqual(j["arithmetic"], arith)
            self.assert_same_fields(j, icr, where, minimum=10)
            self.assertEqual(j["start_status"], icr.start.status)
            self.assertEqual(j["start_facets"], icr.start.facets)
            families = [f for f in (icr.nominal, icr.minimal, icr.maximal) if f is not None]
            self.assertEqual([rs["kind"] for rs in j["region_sets"]], [f.kind for f in families])
            for rs, f in zip(j["region_sets"], families):
                self.assert_same_fields(rs, f, f"{where} {f.kind}", rename=region_set_names)
                self.assertEqual(rs["start_status"], f.start.status)
                self.assertEqual(rs["start_quality"], f.start.quality)
                self.assertEqual(rs["region_sizes"], [len(r) for r in f.regions])

    def test_grasp_fields_agree(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        for arith in ("filtered", "float"):
            j = json.loads(run_cli("grasp", "--mesh", BOX, "--fingers", "4", "--mu", "1/2", "--seed", "3", "--restarts",
                                   "2", "--arith", arith, "--quiet", "--json"))
            r = certgrasp.synthesize(Box.obj(), model, 4, seed=3, restarts=2, arith=arith)
            self.assert_same_fields(j, r, f"grasp {arith}", minimum=10)
            if arith == "filtered":
                self.assertEqual(j["exact_fallbacks"], r.filter.exact_fallbacks)
            self.assertEqual(len(j["grasps"]), len(r.grasps))
            for k, (jg, g) in enumerate(zip(j["grasps"], r.grasps)):
                self.assert_same_fields(jg, g, f"grasp {arith} [{k}]")
                self.assert_same_fields(jg, g.closure, f"grasp {arith} [{k}] closure", minimum=5)


class BatchTest(unittest.TestCase):
    """grasp_quality_batch / wrench_quality_batch: numpy columns equal to the single calls."""

    def grasps(self):
        rng = np.random.default_rng(3)
        rows = [GRASP] + [list(rng.choice(Box.obj().num_points, 4, replace=False)) for _ in range(11)]
        return np.array(rows, dtype=np.int64)

    def test_rows_equal_single_calls(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        grasps = self.grasps()
        for arith in ("filtered", "float"):
            b = certgrasp.grasp_quality_batch(Box.obj(), grasps, model, arith, threads=2, exact_values=True)
            self.assertEqual(len(b), len(grasps))
            self.assertEqual(b.arithmetic, arith)
            self.assertEqual(b.status.dtype, np.int8)
            self.assertEqual(b.force_closure.dtype, np.bool_)
            self.assertEqual(b.quality.dtype, np.float64)
            self.assertEqual(b.errors, {})
            for i, g in enumerate(grasps):
                q = certgrasp.grasp_quality(Box.obj(), [int(x) for x in g], model, arith)
                self.assertEqual(certgrasp.QualityBatch.status_names[b.status[i]], q.status)
                self.assertEqual(bool(b.force_closure[i]), q.force_closure is True)
                self.assertEqual(certgrasp.QualityBatch.certifies_names[b.certifies[i]], q.certifies)
                self.assertEqual(float(b.quality[i]), q.quality)
                if arith == "filtered":
                    self.assertEqual(b.quality_squared[i], q.quality_squared)
            if arith == "float":
                self.assertIsNone(b.quality_squared)
                self.assertFalse(b.by_intervals.any())
            else:  # random grasps are mostly not force closure: proved outside without a hull
                self.assertTrue(b.by_intervals.any())
                outside = certgrasp.QualityBatch.status_names.index("outside")
                self.assertTrue((b.status[b.by_intervals] == outside).all())
        self.assertTrue(b.force_closure[0])

    def test_wrench_sets(self):
        flat = cross_polytope()[:10]  # +-e1..+-e5: rank 5
        b = certgrasp.wrench_quality_batch([cross_polytope(), flat], exact_values=True)
        self.assertEqual([certgrasp.QualityBatch.status_names[s] for s in b.status], ["interior", "degenerate"])
        self.assertEqual(b.quality_squared[0], Fraction(1, 6))

    def test_bad_input_is_refused(self):
        model = certgrasp.hard_finger(mu="1/2")
        with self.assertRaises(ValueError) as e:
            certgrasp.grasp_quality_batch(Box.obj(), np.array([GRASP, [1, 2, 2, 3]]), model)
        self.assertIn("row 1", str(e.exception))
        with self.assertRaises(ValueError):  # floats are not rounded to indices
            certgrasp.grasp_quality_batch(Box.obj(), np.array([GRASP], dtype=float), model)
        with self.assertRaises(ValueError):
            certgrasp.grasp_quality_batch(Box.obj(), np.array(GRASP), model)
        with self.assertRaises(ValueError):
            certgrasp.grasp_quality_batch(Box.obj(), np.array([GRASP]), model, threads=-1)


class IcrTest(unittest.TestCase):
    def test_nominal_regions_match_cli(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2")
        cli = cli_icr("--mu", "1/2", "--alpha", "1/2")
        self.assertEqual(icr.regions_kind, cli["regions_kind"])
        self.assertEqual(regions_as_lists(icr.regions), cli["regions"])
        self.assertTrue(all(r.dtype == np.int64 for r in icr.regions))
        self.assertEqual([int(r[0]) for r in icr.regions], GRASP)
        self.assertEqual(icr.q_s_squared, Fraction(cli["q_s_squared"]))
        self.assertEqual(icr.q_r_squared, Fraction(cli["q_r_squared"]))
        self.assertEqual(icr.q_r_squared, icr.q_s_squared / 4)
        self.assertEqual((icr.q_s, icr.q_r), (cli["q_s"], cli["q_r"]))
        self.assertIsNone(icr.mu_min)
        self.assertIsNone(icr.minimal)
        self.assertTrue(icr.nominal.certified)
        zones = icr.nominal.zones
        self.assertEqual(len(zones), 4)
        self.assertEqual(zones[0]["threshold_squared"], icr.q_r_squared)
        self.assertEqual([[str(x) for x in f["normal"]] for f in zones[0]["facets"]],
                         [f["normal"] for f in cli["zones"][0]["facets"]])

    def test_regions_under_uncertainty_match_cli(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, qr="0.04", kappa="5/4", theta=2,
                                                    dp="0.005")
        cli = cli_icr("--mu", "1/2", "--qr", "0.04", "--kappa", "5/4", "--normal-uncertainty", "2",
                      "--position-uncertainty", "0.005")
        self.assertEqual(icr.regions_kind, "minimal")
        self.assertEqual(regions_as_lists(icr.regions), cli["regions"])
        self.assertEqual(regions_as_lists(icr.minimal_regions), cli["regions"])
        self.assertEqual(regions_as_lists(icr.nominal_regions), cli["nominal_regions"])
        self.assertEqual(regions_as_lists(icr.maximal_regions), cli["maximal_regions"])
        self.assertIsInstance(icr.mu_min, Fraction)
        self.assertEqual(icr.mu_min, Fraction(cli["mu_min"]))
        self.assertEqual(icr.mu_max, Fraction(cli["mu_max"]))
        self.assertEqual(icr.q_r_squared, Fraction(4, 100) ** 2)
        self.assertEqual(icr.minimal.dp, Fraction(5, 1000))
        self.assertFalse(icr.maximal.certified)

    def test_lp_rule_matches_cli_and_contains_primitive(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        lp = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", rule="lp")
        self.assertEqual(regions_as_lists(lp.regions), cli_icr("--mu", "1/2", "--alpha", "1/2", "--rule", "lp")["regions"])
        prim = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2")
        for small, large in zip(regions_as_lists(prim.regions), regions_as_lists(lp.regions)):
            self.assertTrue(set(small) <= set(large))
        for c in lp.nominal.zones:
            self.assertEqual(c["rule"], "lp")
            for f in c["facets"]:
                a2 = sum(x * x for x in f["normal"])
                self.assertGreaterEqual(f["lp_threshold"], 0)
                self.assertGreaterEqual(f["lp_threshold"] ** 2, lp.q_r_squared * a2)

    def test_task_wrenches_match_cli(self):
        # A small cross-polytope task set (inside the start hull): Python and the CLI agree.
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        with tempfile.TemporaryDirectory() as d:
            task = os.path.join(d, "task.txt")
            with open(task, "w") as f:
                for i in range(6):
                    for s in ("1/100", "-1/100"):
                        f.write(" ".join(s if k == i else "0" for k in range(6)) + "\n")
            icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, task_wrenches=task)
            cli = cli_icr("--mu", "1/2", "--task-wrenches", task)
        self.assertEqual(regions_as_lists(icr.regions), cli["regions"])
        self.assertEqual(cli["settings"]["task_wrenches"]["kind"], "polytope")
        self.assertTrue(icr.nominal.certified)

    def test_task_containment_matches_the_closed_form_and_cli(self):
        # CH(+-e_i) holds the box [-1/8, 1/8]^6 with largest scale 1 / (6/8) = 4/3.
        cross = [[(1 if k == i else 0) * s for k in range(6)] for i in range(6) for s in (1, -1)]
        with tempfile.TemporaryDirectory() as d:
            task = os.path.join(d, "box.txt")
            wf = os.path.join(d, "cross.txt")
            with open(task, "w") as f:
                for m in range(64):
                    f.write(" ".join("1/8" if m >> i & 1 else "-1/8" for i in range(6)) + "\n")
            with open(wf, "w") as f:
                for row in cross:
                    f.write(" ".join(map(str, row)) + "\n")
            t = certgrasp.task_containment(cross, task)
            out = os.path.join(d, "q.json")
            run_cli("quality", "--wrenches", wf, "--task-wrenches", task, "--out", out)
            with open(out) as f:
                cli = json.load(f)["task"]
        self.assertTrue(t["contained"])
        self.assertEqual(t["scale"], Fraction(4, 3))
        self.assertEqual(cli["contained"], t["contained"])
        self.assertEqual(Fraction(cli["scale"]), t["scale"])
        with self.assertRaises(ValueError):
            certgrasp.task_containment(cross, task, arith="float")

    def test_paper_rule_and_float_match_cli(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", rule="paper")
        self.assertEqual(regions_as_lists(icr.regions), cli_icr("--mu", "1/2", "--alpha", "1/2", "--rule", "paper")["regions"])
        icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", arith="float")
        self.assertEqual(icr.arithmetic, "float")
        self.assertEqual(regions_as_lists(icr.regions), cli_icr("--mu", "1/2", "--alpha", "1/2", "--arith", "float")["regions"])


class ErrorTest(unittest.TestCase):
    def test_input_errors_are_value_errors(self):
        with self.assertRaises(ValueError) as e:
            certgrasp.hard_finger(mu="-1")
        self.assertIsInstance(e.exception, certgrasp.InputError)
        self.assertEqual(e.exception.field, "mu")
        self.assertIn("must be > 0", str(e.exception))
        with self.assertRaises(ValueError):
            certgrasp.hard_finger(mu="abc")
        with self.assertRaises(ValueError):
            certgrasp.hard_finger(mu="1/2", edges=2)
        with self.assertRaises(ValueError):
            certgrasp.wrench_quality(np.zeros((3, 5)))
        with self.assertRaises(ValueError):
            certgrasp.wrench_quality(cross_polytope(), arith="double")
        with self.assertRaises(ValueError):
            certgrasp.grasp_quality(Box.obj(), [2140, 2140, 2408], certgrasp.hard_finger("1/2"))
        with self.assertRaises(ValueError):
            certgrasp.grasp_quality(Box.obj(), [10 ** 8, 1, 2], certgrasp.hard_finger("1/2"))
        with self.assertRaises(ValueError):
            certgrasp.independent_contact_regions(Box.obj(), GRASP, certgrasp.hard_finger("1/2"))  # no alpha/qr
        with self.assertRaises(ValueError):
            certgrasp.independent_contact_regions(Box.obj(), GRASP, certgrasp.hard_finger("1/2"), alpha=2)
        with self.assertRaises(ValueError):
            certgrasp.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]])
        with self.assertRaises(TypeError):
            certgrasp.hard_finger(mu=object())

    def test_file_errors(self):
        with self.assertRaises(OSError) as e:
            certgrasp.load_object(os.path.join(SOURCE_DIR, "data", "no-such-mesh.off"))
        self.assertIsInstance(e.exception, certgrasp.FileError)
        self.assertIn("no-such-mesh.off", str(e.exception))
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.txt")
            with open(bad, "w") as f:
                f.write("1 2 3\n")
            with self.assertRaises(ValueError) as e:
                certgrasp.read_wrenches(bad)
            self.assertEqual(e.exception.line, 1)

    def test_geometry_errors_are_runtime_errors(self):
        model = certgrasp.hard_finger(mu="1/2")
        # Two contacts on the same face side: not force closure, so no ICRs.
        with self.assertRaises(RuntimeError) as e:
            certgrasp.independent_contact_regions(Box.obj(), [2140, 2139], model, alpha="1/2")
        self.assertIsInstance(e.exception, certgrasp.GeometryError)
        self.assertIn("not force closure", str(e.exception))
        # An open mesh (one triangle) has no solid centroid.
        with self.assertRaises(RuntimeError):
            certgrasp.object_from_arrays(np.eye(3), np.array([[0, 1, 2]]))


class UserErrorTest(unittest.TestCase):
    """A mistake in the arguments is a certgrasp.InputError / FileError carrying the offending data,
    never an InternalError or another RuntimeError, and never silently ignored (each was a finding:
    docs/robustness.md, section "User errors and exit codes")."""

    CUBE = os.path.join(SOURCE_DIR, "data", "cube.off")

    def assert_input_error(self, call, field, *fragments):
        with self.assertRaises(certgrasp.InputError) as e:
            call()
        self.assertEqual(e.exception.field, field, str(e.exception))
        for f in fragments:
            self.assertIn(f, str(e.exception))
        return e.exception

    def test_write_ply_colours_that_do_not_fit_the_mesh(self):
        mesh = certgrasp.read_mesh(self.CUBE)  # 8 vertices, 12 faces
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "never.ply")
            e = self.assert_input_error(lambda: certgrasp.write_ply(p, mesh, face_colors=np.zeros((3, 3), dtype=np.uint8)),
                                        "face colours", "one colour per face is needed: there are 12 faces")
            self.assertEqual(e.value, "3 colours")
            # np.zeros((3, 3)) is float64: refused for its type before its count
            self.assert_input_error(lambda: certgrasp.write_ply(p, mesh, face_colors=np.zeros((3, 3))),
                                    "face_colors", "integer colours 0..255")
            self.assert_input_error(lambda: certgrasp.write_ply(p, mesh, vertex_colors=[[1, 2, 3]] * 2),
                                    "vertex colours", "there are 8 vertices")
            self.assert_input_error(lambda: certgrasp.write_ply(p, mesh, face_colors=np.full((12, 3), 0.5)),
                                    "face_colors", "integer colours 0..255")  # was truncated to 0
            e = self.assert_input_error(lambda: certgrasp.write_ply(p, mesh, face_colors=np.full((12, 3), 256)),
                                        "face_colors", "row 0 has a colour component outside 0..255")  # was 0
            self.assertEqual(e.value, "256")
            self.assertEqual(os.listdir(d), [])
            certgrasp.write_ply(p, mesh, face_colors=np.full((12, 3), 255), vertex_colors=[[0, 0, 0]] * 8)
            self.assertEqual(certgrasp.read_mesh(p).num_faces, 12)

    def test_mesh_with_a_non_finite_vertex(self):
        for x in (float("nan"), float("inf")):
            self.assert_input_error(lambda: certgrasp.Mesh([[0, 0, 0], [1, 0, x], [0, 1, 0]], [[0, 1, 2]]),
                                    "vertices", "vertex 1 has a non-finite coordinate")

    def test_contact_model_refuses_parameters_the_model_does_not_use(self):
        self.assert_input_error(lambda: certgrasp.contact_model("hard", "1/2", mu_torsion="1/5"), "mu_torsion",
                                "is not a parameter of the hard model")
        self.assert_input_error(lambda: certgrasp.contact_model("sfe", "1/2", mu_torsion="1/5", edges=6), "edges",
                                "is not a parameter of the sfe model")
        self.assert_input_error(lambda: certgrasp.contact_model("sfl", "1/2", mu_torsion="1/5", J=4), "J")
        self.assert_input_error(lambda: certgrasp.contact_model("hard", "1/2", K=2), "K")
        sfe = certgrasp.contact_model("sfe", "1/2", mu_torsion="1/5", J=4, K=2)
        self.assertEqual(repr(sfe), repr(certgrasp.soft_finger_elliptic("1/2", "1/5", J=4, K=2)))
        self.assertEqual(repr(certgrasp.contact_model("sfe", "1/2", mu_torsion="1/5")),
                         repr(certgrasp.soft_finger_elliptic("1/2", "1/5")))
        self.assertEqual(certgrasp.contact_model("hard", "1/2").edges, 8)
        for name, value in (("mu", "1/2"), ("edges", 4), ("mu_torsion", "1/5"), ("J", 4), ("K", 2)):
            self.assert_input_error(lambda: certgrasp.contact_model("frictionless", **{name: value}), name,
                                    "is not a parameter of the frictionless model")
        self.assert_input_error(lambda: certgrasp.contact_model("hard"), "mu", "the hard model needs mu")
        fl = certgrasp.contact_model("frictionless")
        self.assertEqual((fl.type, fl.primitives_per_contact, fl.mu), ("frictionless", 1, Fraction(0)))
        self.assertEqual(repr(fl), repr(certgrasp.frictionless()))
        self.assertEqual(certgrasp.frictionless("outer").linearisation, "outer")

    def test_contact_of_out_of_range(self):
        for bad in (2 ** 40, 2 ** 70):
            self.assert_input_error(lambda: certgrasp.Wrenches(np.eye(6), contact_of=[bad] * 6), "contact_of",
                                    "contact index out of range")
        self.assert_input_error(lambda: certgrasp.Wrenches(np.eye(6), contact_of=[0.5] * 6), "contact_of")
        self.assertEqual(certgrasp.Wrenches(np.eye(6), contact_of=np.arange(6)).num_contacts, 6)

    def test_cross_check_tolerance(self):
        for bad in (float("nan"), float("inf"), -1.0):
            self.assert_input_error(lambda: certgrasp.cross_check(cross_polytope(), relative_tolerance=bad),
                                    "relative tolerance", "must be a finite number >= 0")

    def test_icr_negative_threads(self):
        obj = certgrasp.load_object(self.CUBE)
        self.assert_input_error(
            lambda: certgrasp.independent_contact_regions(obj, [8, 10, 0, 2, 4, 6], certgrasp.hard_finger("1/2"),
                                                          alpha="1/2", threads=-1),
            "threads", "must be >= 0")

    def test_result_file_values_that_are_no_point_index(self):
        base = {"command": "icr", "mesh": self.CUBE, "contacts": [8, 10, 0, 2, 4, 6],
                "regions": [[8], [10], [0], [2], [4], [6]]}
        cases = [
            (dict(base, contacts=[2 ** 32 + 8, 10, 0, 2, 4, 6]), "4294967304, which is no point index"),  # was 8
            (dict(base, regions=[[2 ** 32]]), "regions[0] holds 4294967296"),  # was 0
            (dict(base, center=["0", "0"]), "center is not three exact numbers"),  # was ignored
            (dict(base, center="0,0,0"), "center is not three exact numbers"),
            (dict(base, num_points=-1), "num_points is not a number of points"),
            (dict(base, num_points=2 ** 63), "num_points is not a number of points"),
        ]
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "r.json")
            for doc, fragment in cases:
                with open(p, "w") as f:
                    json.dump(doc, f)
                with self.assertRaises(certgrasp.FileError) as e:
                    certgrasp.read_result_file(p)
                self.assertIn(fragment, str(e.exception))
                self.assertEqual(e.exception.path, p)

    @unittest.skipUnless(__import__("importlib").util.find_spec("matplotlib"), "matplotlib not importable")
    def test_render_title_is_limited(self):
        from certgrasp import render

        scene = {"kind": "faces", "vertices": np.eye(3), "faces": [[0, 1, 2]]}
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "never.png")
            with self.assertRaises(render.SceneError) as e:
                render.render_scene(scene, p, elev=30, azim=-60, size=(64, 64), title="a" * 100000)
            self.assertIn("title: at most 500 characters fit a picture (got 100000)", str(e.exception))
            self.assertEqual(os.listdir(d), [])


def readme_block(readme, word):
    """The first ```python block of `readme` (relative to the source) that contains `word`."""
    with open(os.path.join(SOURCE_DIR, readme)) as f:
        return next(b for b in re.findall(r"```python\n(.*?)```", f.read(), re.S) if word in b)


def run_in_source_dir(code):
    """Runs `code` from the top-level directory (as the READMEs say); returns its globals."""
    cwd = os.getcwd()
    os.chdir(SOURCE_DIR)
    try:
        env = {}
        exec(code, env)
    finally:
        os.chdir(cwd)
    return env


class ReadmeExampleTest(unittest.TestCase):
    def test_python_readme_example(self):
        code = readme_block(os.path.join("python", "README.md"), "")
        self.assertLessEqual(len(code.strip().splitlines()), 5)
        env = run_in_source_dir(code)
        self.assertTrue(env["q"].force_closure)
        self.assertEqual(regions_as_lists(env["icr"].regions), cli_icr("--mu", "1/2", "--alpha", "1/2")["regions"])


class ReadmeBatchExampleTest(unittest.TestCase):
    def test_readme_batch_example(self):
        # The top-level README's batch example, run as written: 10,000 rows, each certified, and
        # the float mode's extra force-closure grasps are exactly the boundary ones.
        env = run_in_source_dir(readme_block("README.md", "grasp_quality_batch"))
        batch = env["batch"]
        self.assertEqual(len(batch), 10000)
        names = certgrasp.QualityBatch.status_names
        certifies = certgrasp.QualityBatch.certifies_names
        fc = batch.force_closure
        self.assertTrue(all(certifies[c] == "force_closure" for c in batch.certifies[fc]))
        self.assertTrue(all(certifies[c] == "nothing" for c in batch.certifies[~fc]))
        fb = certgrasp.grasp_quality_batch(env["obj"], env["grasps"], env["model"], "float")
        extra = fb.force_closure & ~fc
        self.assertFalse((fc & ~fb.force_closure).any())
        self.assertTrue(all(names[s] == "boundary" for s in batch.status[extra]))


class SynthesisTest(unittest.TestCase):
    def test_synthesize_small(self):
        model = certgrasp.hard_finger(mu="1/2")
        calls = []
        r = certgrasp.synthesize(Box.obj(), model, 4, seed=3, restarts=1, max_iterations=10,
                                 verify_local_optimum=False, progress=lambda *a: calls.append(a))
        self.assertTrue(calls)
        self.assertGreater(r.evaluations, 0)
        self.assertEqual(r.restarts_done, 1)
        for g in r.grasps:
            self.assertTrue(g.exact.force_closure)
            self.assertEqual(g.exact.quality_squared,
                             certgrasp.grasp_quality(Box.obj(), list(g.contacts), model).quality_squared)
        with self.assertRaises(ValueError):
            certgrasp.synthesize(Box.obj(), model, 1)

    def test_icr_objective_matches_cli_and_the_regions(self):
        model = certgrasp.hard_finger(mu="1/2", edges=4)
        r = certgrasp.synthesize(Box.obj(), model, 4, seed=3, restarts=3, max_iterations=20, objective="icr-total",
                                 icr_qr="0.05", candidates=3, best=2)
        self.assertTrue(r.grasps)
        totals = [g.region_total for g in r.grasps]
        self.assertEqual(totals, sorted(totals, reverse=True))
        for g in r.grasps:
            icr = certgrasp.independent_contact_regions(Box.obj(), list(g.contacts), model, qr="0.05")
            self.assertEqual(list(g.region_sizes), [len(x) for x in icr.regions])
            self.assertEqual(g.region_total, sum(len(x) for x in icr.regions))
        j = json.loads(run_cli("grasp", "--mesh", BOX, "--fingers", "4", "--mu", "1/2", "--edges", "4", "--seed", "3",
                               "--restarts", "3", "--iterations", "20", "--objective", "icr-total", "--icr-qr", "0.05",
                               "--candidates", "3", "--best", "2", "--json", "-q"))
        self.assertEqual(j["objective"], "icr-total")
        self.assertEqual([g["contacts"] for g in j["grasps"]], [list(g.contacts) for g in r.grasps])
        self.assertEqual([g["region_sizes"] for g in j["grasps"]], [list(g.region_sizes) for g in r.grasps])
        with self.assertRaises(certgrasp.InputError):
            certgrasp.synthesize(Box.obj(), model, 4, restarts=1, objective="icr-min", arith="float")
        with self.assertRaises(certgrasp.InputError):
            certgrasp.synthesize(Box.obj(), model, 4, restarts=1, icr_qr="0.05")

    def test_progress_exception_propagates(self):
        def stop(*_):
            raise KeyError("stop")
        with self.assertRaises(KeyError):
            certgrasp.synthesize(Box.obj(), certgrasp.hard_finger("1/2"), 4, restarts=1, progress=stop)

    def test_certification_engines_agree(self):
        model = certgrasp.hard_finger(mu="1/2")
        runs = {a: certgrasp.synthesize(Box.obj(), model, 4, seed=3, restarts=1, max_iterations=10,
                                        verify_local_optimum=False, arith=a) for a in ("filtered", "exact")}
        self.assertEqual(runs["filtered"].arithmetic, "filtered")
        self.assertEqual(runs["exact"].filter.hulls, 0)  # the exact engine never filters
        self.assertEqual([list(g.contacts) for g in runs["filtered"].grasps],
                         [list(g.contacts) for g in runs["exact"].grasps])
        for g in runs["exact"].grasps:
            self.assertEqual(g.quality_squared, g.exact.quality_squared)
            self.assertEqual(g.closure.arithmetic, "exact")
        with self.assertRaises(certgrasp.InputError):
            certgrasp.synthesize(Box.obj(), model, 4, restarts=1, arith="single")

    def test_float_arithmetic_returns_float_answers(self):
        model = certgrasp.hard_finger(mu="1/2")
        # Without the local-optimum check: the certified run would move on from an exactly
        # improvable end point, the float run does not.
        kw = dict(seed=3, restarts=1, max_iterations=10, verify_local_optimum=False)
        fl = certgrasp.synthesize(Box.obj(), model, 4, arith="float", **kw)
        ref = certgrasp.synthesize(Box.obj(), model, 4, arith="filtered", **kw)
        self.assertEqual(fl.arithmetic, "float")
        self.assertEqual(fl.exact_evaluations, 0)
        self.assertEqual([list(g.contacts) for g in fl.grasps], [list(g.contacts) for g in ref.grasps])
        for g in fl.grasps:
            self.assertIsNone(g.exact)
            self.assertEqual(g.closure.arithmetic, "float")
            self.assertFalse(g.certified)
            self.assertIsNone(g.quality_squared)
            # The same float answer as an independent float evaluation of the grasp.
            alone = certgrasp.grasp_quality(Box.obj(), list(g.contacts), model, arith="float")
            self.assertEqual(g.quality, alone.quality)
            self.assertEqual(g.float_quality, alone.quality)


class InterruptTest(unittest.TestCase):
    """Ctrl-C (SIGINT) during a long call raises KeyboardInterrupt within a few seconds; progress."""

    def seconds_to_interrupt(self, call, delay=0.5):
        """Sends SIGINT to this process `delay` seconds into call(); returns the seconds from the
        signal to the KeyboardInterrupt."""
        previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # a runner may ignore it
        sent = []
        timer = threading.Timer(delay, lambda: (sent.append(time.monotonic()), os.kill(os.getpid(), signal.SIGINT)))
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                call()
            return time.monotonic() - sent[0]
        finally:
            timer.cancel()
            timer.join()
            signal.signal(signal.SIGINT, previous)

    def test_ctrl_c_stops_a_long_grasp_quality(self):
        grasp = list(range(0, Box.obj().num_points, 2))  # thousands of wrenches: minutes of qhull
        model = certgrasp.hard_finger(mu="1/2")
        self.assertLess(self.seconds_to_interrupt(lambda: certgrasp.grasp_quality(Box.obj(), grasp, model)), 5)

    def test_ctrl_c_stops_a_long_icr(self):
        model = certgrasp.hard_finger(mu="1/2", edges=256)  # minutes long (as tests/robustness/interrupt_test.cpp)
        self.assertLess(self.seconds_to_interrupt(
            lambda: certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2")), 5)

    def test_ctrl_c_stops_a_long_synthesis(self):
        model = certgrasp.hard_finger(mu="1/2")
        self.assertLess(self.seconds_to_interrupt(
            lambda: certgrasp.synthesize(Box.obj(), model, 4, restarts=100000)), 5)

    def test_icr_progress_reports_every_region(self):
        model = certgrasp.hard_finger(mu="1/2")
        calls = []
        r = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2",
                                                  progress=lambda *a: calls.append(a))
        finals = {stage: done for stage, done, total in calls if done == total}
        for i, region in enumerate(r.nominal.regions):
            self.assertIn(f"nominal region {i + 1}", finals)
        plain = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2")
        self.assertEqual(regions_as_lists(r.nominal.regions), regions_as_lists(plain.nominal.regions))

    def test_progress_exception_propagates_from_quality(self):
        def stop(*_):
            raise KeyError("stop")
        with self.assertRaises(KeyError):
            certgrasp.grasp_quality(Box.obj(), GRASP, certgrasp.hard_finger(mu="1/2"), progress=stop)


class ReportTest(unittest.TestCase):
    def test_threads_give_the_same_regions(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        serial = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", threads=1)
        parallel = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2", threads=3)
        self.assertEqual((serial.threads, parallel.threads), (1, 3))
        self.assertEqual(regions_as_lists(serial.regions), regions_as_lists(parallel.regions))
        self.assertGreater(serial.filter.hulls, 0)

    def test_result_file_is_the_cli_document(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "result.json")
            run_cli("icr", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)), "--quiet", "--out", out,
                    "--mu", "1/2", "--alpha", "1/2", "--normal-uncertainty", "2")
            with open(out) as f:
                doc = json.load(f)
            r = certgrasp.read_result_file(out)
            self.assertEqual(r.command, "icr")
            self.assertEqual(r.contacts, GRASP)
            self.assertEqual(r.regions, doc["regions"])
            self.assertEqual(r.regions_named("maximal"), doc["maximal_regions"])
            self.assertEqual(r.settings, doc["settings"])
            self.assertEqual(list(r.center), [Fraction(c) for c in doc["center"]])
            for key, value in r.to_json().items():
                self.assertEqual(value, doc[key], key)
            self.assertEqual(r.object().num_points, doc["num_points"])
            bad = os.path.join(d, "bad.json")
            doc["regions"][1] = ["x"]
            with open(bad, "w") as f:
                json.dump(doc, f)
            with self.assertRaises(certgrasp.FileError) as e:
                certgrasp.read_result_file(bad)
            self.assertEqual(e.exception.path, bad)
            self.assertIn("regions[1]", str(e.exception))

    def test_region_ply_is_the_cli_file(self):
        model = certgrasp.hard_finger(mu="1/2", edges=8)
        icr = certgrasp.independent_contact_regions(Box.obj(), GRASP, model, alpha="1/2")
        with tempfile.TemporaryDirectory() as d:
            mine, cli = os.path.join(d, "mine.ply"), os.path.join(d, "cli.ply")
            certgrasp.write_region_ply(mine, Box.obj(), [list(map(int, r)) for r in icr.regions], GRASP)
            run_cli("icr", "--mesh", BOX, "--contacts", ",".join(map(str, GRASP)), "--quiet", "--out",
                    os.path.join(d, "r.json"), "--mu", "1/2", "--alpha", "1/2", "--ply", cli)
            with open(mine) as a, open(cli) as b:
                self.assertEqual(a.read(), b.read())


if __name__ == "__main__":
    unittest.main()
