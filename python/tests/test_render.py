"""Tests of `certgrasp render` (src/cli/render_command.cpp + python/certgrasp/render.py), run by
CTest as `render_png` with Debian's /usr/bin/python3. Exits with 77 (CTest: skipped) when
matplotlib is not importable.

The picture is checked from its pixels, read back with matplotlib: its size, and for every
finger's region a clearly visible patch of that region's hue, also without the legend, so a
picture without the regions fails. Also: a failed render leaves no file, a missing matplotlib or
python3 gives exit code 5 and one line, a signal leaves a whole PNG or none and no temporary
file, and the PNG is never an input, a directory or a replaced link or device.

Environment (set by python/CMakeLists.txt): CERTGRASP_CLI, CERTGRASP_PYTHON_DIR (the directory
holding the built package certgrasp/), CERTGRASP_SOURCE_DIR.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get(
    "CERTGRASP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("CERTGRASP_CLI", os.path.join(SOURCE_DIR, "build", "certgrasp"))
PYTHON_DIR = os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(SOURCE_DIR, "build", "python"))
BOX = os.path.join(SOURCE_DIR, "data", "box.off")
GRASP = "2140,2212,2408,2646"
# The colours of certgrasp.render.PALETTE / `icr --ply`, written out here independently.
REGION_RGB = [(228, 26, 28), (55, 126, 184), (77, 175, 74), (152, 78, 163)]


def run(*args, env=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, cwd=SOURCE_DIR, timeout=600, env=env)


def hue_pixels(img, rgb, tol=0.04):
    """Number of pixels whose colour is a shade (0.25..1 times) of `rgb`: the direction of the
    colour vector within `tol` (chromaticity), bright enough not to be a dark edge."""
    import numpy as np

    c = np.asarray(rgb, dtype=float) / 255
    c_dir = c / np.linalg.norm(c)
    px = img[..., :3].reshape(-1, 3).astype(float)
    norm = np.linalg.norm(px, axis=1)
    ok = norm > 0.25 * np.linalg.norm(c)
    cos = np.zeros(len(px))
    cos[ok] = (px[ok] @ c_dir) / norm[ok]
    return int(np.count_nonzero(ok & (cos > 1 - tol) & (norm <= np.linalg.norm(c) * 1.02)))


class RenderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix=f"certgrasp-render-test-{os.getpid()}-")
        cls.result = os.path.join(cls.tmp.name, "result.json")
        p = run("icr", "--mesh", BOX, "--contacts", GRASP, "--mu", "1/2", "--alpha", "1/5", "--quiet",
                "--out", cls.result)
        assert p.returncode == 0, p.stderr
        with open(cls.result) as f:
            cls.icr = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def read_png(self, path):
        import matplotlib.image

        with open(path, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        return matplotlib.image.imread(path)

    def test_regions_and_contacts_visible(self):
        out = self.path("regions.png")
        p = run("render", self.result, "--png", out, "--size", "640x480")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("wrote", p.stderr)
        img = self.read_png(out)
        self.assertEqual(img.shape[:2], (480, 640))
        self.assertEqual(len(self.icr["regions"]), 4)
        for i, rgb in enumerate(REGION_RGB):
            self.assertGreater(hue_pixels(img, rgb), 250, f"region {i + 1} colour {rgb} not visible")
        # the contacts are black dots with a black line: clearly more near-black pixels than text
        dark = (img[..., :3].max(axis=2) < 0.08).sum()
        self.assertGreater(dark, 200)

    def test_regions_drawn_on_the_object(self):
        # Without the legend every region's colour must still be there: on the object. The box's
        # four contacts lie on four side faces, so the default (auto) adds the second view.
        out = self.path("noleg.png")
        p = run("render", self.result, "--png", out, "--no-legend", "--size", "640x480", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stderr, "")
        img = self.read_png(out)
        for i, rgb in enumerate(REGION_RGB):
            self.assertGreater(hue_pixels(img, rgb), 250, f"region {i + 1} colour {rgb} not on the object")

    def test_one_given_view(self):
        out = self.path("oneview.png")
        p = run("render", self.result, "--png", out, "--no-legend", "--elev", "20", "--azim", "-135",
                "--views", "1", "--size", "400x300", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        img = self.read_png(out)
        self.assertEqual(img.shape[:2], (300, 400))
        # from this side the regions of fingers 2 and 4 face the camera, 1 and 3 are behind
        seen = [hue_pixels(img, rgb) > 100 for rgb in REGION_RGB]
        self.assertEqual(seen, [False, True, False, True])

    def grasp_json(self, name, restarts):
        """The JSON of `grasp --json` on the box (4 fingers), written to `name`."""
        path = self.path(name)
        p = run("grasp", "--mesh", BOX, "--fingers", "4", "--mu", "1/2", "--restarts", str(restarts), "--json",
                "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(path, "w") as f:
            f.write(p.stdout)
        return path

    def test_grasp_json(self):
        grasp = self.grasp_json("grasp.json", 1)
        out = self.path("grasp.png")
        p = run("render", grasp, "--png", out, "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(self.read_png(out).shape[:2], (600, 800))

    def test_errors_leave_no_file(self):
        out = self.path("never.png")
        bad = self.path("bad.json")
        with open(bad, "w") as f:
            json.dump(dict(self.icr, regions=[[10 ** 6]]), f)
        cases = [
            (("render", self.result), 1),                                  # --png missing
            (("render", self.result, "--png", out, "--size", "12x5000"), 2),
            (("render", self.result, "--png", out, "--elev", "91"), 2),
            (("render", self.path("missing.json"), "--png", out), 2),
            (("render", bad, "--png", out), 2),                            # region point out of range
            (("render", self.result, "--png", out, "--regions", "maximal"), 2),  # no uncertainty
            (("render", self.result, "--png", out, "--python", self.path("no-such-python")), 5),
        ]
        for args, code in cases:
            p = run(*args)
            self.assertEqual(p.returncode, code, f"{args}: {p.stderr}")
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertTrue(p.stderr.startswith("certgrasp: error: "), p.stderr)
            self.assertFalse(os.path.exists(out))

    def test_signal_leaves_whole_png_or_none_and_no_temporary_files(self):
        import signal
        import time

        for sig, group in ((signal.SIGTERM, False), (signal.SIGINT, True)):
            with self.subTest(signal=sig.name):
                tmpdir = tempfile.mkdtemp(dir=self.tmp.name)
                out = self.path(f"signal-{sig.name}.png")
                env = dict(os.environ, TMPDIR=tmpdir)
                p = subprocess.Popen([CLI, "render", self.result, "--png", out], cwd=SOURCE_DIR, env=env,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
                time.sleep(0.5)
                if group:  # Ctrl-C: the whole process group, the script included
                    os.killpg(p.pid, sig)
                else:
                    p.send_signal(sig)
                _, err = p.communicate(timeout=600)
                self.assertIn(p.returncode, (0, 128 + sig, -sig), err)
                self.assertEqual(os.listdir(tmpdir), [])
                if os.path.exists(out):  # finished before the signal: whole
                    with open(out, "rb") as f:
                        data = f.read()
                    self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
                    self.assertEqual(data[-8:-4], b"IEND")
                self.assertEqual([n for n in os.listdir(self.tmp.name) if n.startswith(".")], [])

    def test_missing_matplotlib(self):
        # An interpreter that cannot see Debian's packages: python3 -S (no site directories).
        fake = self.path("python-without-site")
        with open(fake, "w") as f:
            f.write(f"#!/bin/sh\nexec {sys.executable} -S \"$@\"\n")
        os.chmod(fake, 0o755)
        out = self.path("nompl.png")
        p = run("render", self.result, "--png", out, "--python", fake)
        self.assertEqual(p.returncode, 5, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("python3-matplotlib", p.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual([n for n in os.listdir(self.tmp.name) if n.startswith(".certgrasp")], [])

    def test_figure_and_file_formats(self):
        # Without a path a matplotlib Figure comes back (what a notebook displays); with one, the
        # format follows the extension (or `format`): PNG, PDF, SVG, each recognised by its
        # header; another format is refused before anything is written.
        sys.path.insert(0, PYTHON_DIR)
        import certgrasp
        from certgrasp import render
        from matplotlib.figure import Figure

        obj = certgrasp.load_object(BOX)
        contacts = [int(c) for c in GRASP.split(",")]
        regions = [r for r in self.icr["regions"]]
        fig = render.render_regions(obj, contacts, regions, views=1, size=(320, 240))
        self.assertIsInstance(fig, Figure)
        self.assertEqual(len(fig.axes), 1)
        self.assertEqual(tuple(int(x) for x in fig.get_size_inches() * fig.dpi), (320, 240))
        heads = {"x.png": b"\x89PNG", "x.pdf": b"%PDF", "x.svg": b"<?xml"}
        for name, head in heads.items():
            render.render_regions(obj, contacts, regions, self.path(name), views=1, size=(200, 150))
            with open(self.path(name), "rb") as f:
                self.assertEqual(f.read(len(head)), head, name)
        render.render_regions(obj, contacts, regions, self.path("forced.png"), views=1, size=(200, 150),
                              format="svg")
        with open(self.path("forced.png"), "rb") as f:
            self.assertEqual(f.read(5), b"<?xml")
        with self.assertRaises(render.SceneError):
            render.render_regions(obj, contacts, regions, self.path("x.jpg"))
        self.assertFalse(os.path.exists(self.path("x.jpg")))

    def test_one_face_regions_are_visible(self):
        # Regions of one face each (the contact's own face): the contact marker must not hide
        # them; every region colour shows in the picture.
        sys.path.insert(0, PYTHON_DIR)
        import certgrasp
        from certgrasp import render

        obj = certgrasp.load_object(BOX)
        contacts = [int(c) for c in GRASP.split(",")]
        out = self.path("one-face.png")
        render.render_regions(obj, contacts, [[c] for c in contacts], out, size=(800, 600), legend=False, views=2)
        img = self.read_png(out)
        for i, rgb in enumerate(REGION_RGB):
            self.assertGreater(hue_pixels(img, rgb), 0, f"region {i + 1} of one face is hidden")

    def _box_and_render(self):
        sys.path.insert(0, PYTHON_DIR)
        import certgrasp
        from certgrasp import render

        return certgrasp, certgrasp.load_object(BOX), render

    @staticmethod
    def _camera(elev, azim):
        # matplotlib's view_init(elev, azim): the camera direction, written out here
        import math

        e, a = math.radians(elev), math.radians(azim)
        return (math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e))

    def test_no_debug_text_on_the_picture(self):
        # The chosen views are reported by the program (stderr), not printed on the picture: the
        # figure's only texts are the title and the legend's.
        _, obj, render = self._box_and_render()
        contacts = [int(c) for c in GRASP.split(",")]
        for views in (1, 2):
            fig = render.render_regions(obj, contacts, self.icr["regions"], views=views, size=(400, 300),
                                        title="the title")
            texts = [t.get_text() for t in fig.texts]
            self.assertEqual(texts, ["the title"], texts)
            for ax in fig.axes:
                for t in ax.texts:
                    self.assertNotIn("elev", t.get_text())

    def test_legend_names_regions_not_visible_in_the_view(self):
        # One-face regions at the four contacts, one fixed view: a region whose face turns away
        # from the camera (outward normal . camera <= 0, computed here from the mesh) is named
        # "not visible" in the legend, the others are not.
        _, obj, render = self._box_and_render()
        contacts = [int(c) for c in GRASP.split(",")]
        V, F = obj.mesh.vertices, obj.mesh.faces
        for elev, azim in ((30, -60), (-30, 120), (20, 45)):
            d = self._camera(elev, azim)
            fig = render.render_regions(obj, contacts, [[c] for c in contacts], views=1, elev=elev, azim=azim,
                                        size=(400, 300))
            labels = [t.get_text() for t in fig.legends[0].get_texts()]
            for i, c in enumerate(contacts):
                a, b, cc = (V[k] for k in F[c])
                n = [(b[1] - a[1]) * (cc[2] - a[2]) - (b[2] - a[2]) * (cc[1] - a[1]),
                     (b[2] - a[2]) * (cc[0] - a[0]) - (b[0] - a[0]) * (cc[2] - a[2]),
                     (b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0])]
                facing = sum(x * y for x, y in zip(n, d)) > 0
                self.assertEqual("not visible" in labels[i], not facing, (elev, azim, labels[i]))

    def test_small_regions_above_the_contact_markers(self):
        # A region of at most render.SMALL_REGION faces is drawn over the finger lines, outlined,
        # and its contact marker is a ring without fill, so the marker cannot hide it; a large
        # region keeps a filled marker.
        from mpl_toolkits.mplot3d.art3d import Path3DCollection, Poly3DCollection

        _, obj, render = self._box_and_render()
        contacts = [int(c) for c in GRASP.split(",")]
        regions = [[contacts[0]], list(self.icr["regions"][1])]
        self.assertGreater(len(regions[1]), render.SMALL_REGION)
        fig = render.render_regions(obj, contacts[:2], regions, views=1, elev=30, azim=-60, size=(400, 300))
        ax = fig.axes[0]
        lines = [l.get_zorder() for l in ax.lines if l.get_color() == "black"]
        polys = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
        over = [c for c in polys if c.get_zorder() > max(lines)]
        face = obj.mesh.vertices[obj.mesh.faces[contacts[0]]]
        d = self._camera(30, -60)
        facing = sum(x * y for x, y in zip(-obj.normals[contacts[0]], d)) > 0
        self.assertEqual(len(over), 1 if facing else 0)
        if facing:
            self.assertTrue(((over[0]._vec[:3].T[:3] - face) ** 2).sum() < 1e-9 * (1 + (face ** 2).sum()))
        markers = [c for c in ax.collections if isinstance(c, Path3DCollection) and c.get_sizes()[0] >= 40]
        self.assertEqual(len(markers), 2)
        self.assertEqual(markers[0].get_facecolor().shape[0], 0)  # a ring: no fill
        self.assertEqual(markers[1].get_facecolor().shape[0], 1)

    def test_outline_of_a_second_result(self):
        # `render SOFT --outline HARD`: the hard finger's regions as black outlines over the soft
        # finger's colours. The drawn segments are exactly the boundary edges of each outline
        # region (edges of one of its faces only) whose face looks at the camera, found here by
        # brute force over the mesh.
        certgrasp, obj, render = self._box_and_render()
        soft = self.path("soft.json")
        p = run("icr", "--mesh", BOX, "--contacts", GRASP, "--model", "sfl", "--mu", "1/2", "--mu-torsion", "1/4",
                "--alpha", "1/5", "--quiet", "--out", soft)
        self.assertEqual(p.returncode, 0, p.stderr)
        fig = render.render_result(soft, views=1, elev=30, azim=-60, size=(400, 300), outline=self.result,
                                   outline_label="hard finger")
        from mpl_toolkits.mplot3d.art3d import Line3DCollection

        segs = []
        for c in fig.axes[0].collections:
            if isinstance(c, Line3DCollection):
                segs += [tuple(sorted(tuple(round(float(x), 9) for x in pt) for pt in seg)) for seg in c._segments3d]
        V, F = obj.mesh.vertices, obj.mesh.faces
        d = self._camera(30, -60)
        expected = []
        for region in self.icr["regions"]:
            count, owner = {}, {}
            for f in region:
                for a, b in ((F[f][0], F[f][1]), (F[f][1], F[f][2]), (F[f][2], F[f][0])):
                    k = (min(a, b), max(a, b))
                    count[k] = count.get(k, 0) + 1
                    owner[k] = f
            for k, n in count.items():
                if n == 1 and sum(x * y for x, y in zip(-obj.normals[owner[k]], d)) > 0:
                    expected.append(tuple(sorted(tuple(round(float(x), 9) for x in V[v]) for v in k)))
        self.assertGreater(len(expected), 10)
        self.assertEqual(sorted(segs), sorted(expected))
        self.assertIn("hard finger", [t.get_text() for t in fig.legends[0].get_texts()])
        # the CLI passes it on; wrong uses are refused with no file
        out = self.path("outline.png")
        p = run("render", soft, "--png", out, "--outline", self.result, "--outline-label", "hard", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(self.read_png(out).shape[:2], (600, 800))
        grasp = self.grasp_json("grasp-outline.json", 2)
        other = self.path("other.json")
        ellipsoid = os.path.join(SOURCE_DIR, "data", "ellipsoid.off")
        p = run("grasp", "--mesh", ellipsoid, "--mu", "1/2", "--fingers", "4", "--restarts", "2", "--json", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run("icr", "--mesh", ellipsoid, "--contacts", ",".join(map(str, json.loads(p.stdout)["grasps"][0]["contacts"])),
                "--mu", "1/2", "--alpha", "1/5", "--quiet", "--out", other)
        self.assertEqual(p.returncode, 0, p.stderr)
        for args, words in ((["--outline-label", "x"], "outline"), (["--outline", grasp], "no regions"),
                            (["--outline", self.path("missing.json")], "missing.json")):
            with self.subTest(args=args):
                p = run("render", soft, "--png", self.path("never.png"), *args, "--quiet")
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertIn(words, p.stderr)
                self.assertFalse(os.path.exists(self.path("never.png")))
        p = run("render", soft, "--png", self.path("never.png"), "--outline", other, "--quiet")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("points", p.stderr)
        self.assertFalse(os.path.exists(self.path("never.png")))

    def test_title_prints_mu_in_decimals(self):
        _, _, render = self._box_and_render()
        for text, shown in (("1/5", "0.2"), ("3/10", "0.3"), ("1/2", "0.5"), ("1/3", "0.3333"), ("2", "2"),
                            ("1/8", "0.125")):
            title = render.default_title({"command": "icr", "settings": {"model": "hard", "mu": text}})
            self.assertIn(f"mu = {shown},", title + ",")

    def test_out_writes_png_pdf_or_svg_by_extension(self):
        # `render --out FILE`: the format by the extension; another extension is refused with no
        # file; --png and --out exclude each other.
        for name, head in (("out.svg", b"<?xml"), ("out.pdf", b"%PDF"), ("out.png", b"\x89PNG")):
            p = run("render", self.result, "--out", self.path(name), "--views", "1", "--size", "200x150", "--quiet")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(self.path(name), "rb") as f:
                self.assertEqual(f.read(len(head)), head, name)
        p = run("render", self.result, "--out", self.path("out.jpg"), "--quiet")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("format", p.stderr)
        self.assertFalse(os.path.exists(self.path("out.jpg")))
        p = run("render", self.result, "--png", self.path("a.png"), "--out", self.path("b.svg"))
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertFalse(os.path.exists(self.path("a.png")) or os.path.exists(self.path("b.svg")))

    def test_format_options_choose_the_format_whatever_the_name(self):
        # --png / --pdf / --svg write that format under any file name; two of them are a usage error.
        for option, head in (("--pdf", b"%PDF"), ("--svg", b"<?xml"), ("--png", b"\x89PNG")):
            name = self.path("picture" + option.replace("-", "_") + ".img")
            p = run("render", self.result, option, name, "--views", "1", "--size", "200x150", "--quiet")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(name, "rb") as f:
                self.assertEqual(f.read(len(head)), head, option)
        p = run("render", self.result, "--pdf", self.path("a.pdf"), "--svg", self.path("b.svg"))
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertFalse(os.path.exists(self.path("a.pdf")) or os.path.exists(self.path("b.svg")))

    def test_python_entry_point(self):
        # `python3 -m certgrasp.render` is the program behind `certgrasp render`: same exit codes.
        env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
        out = self.path("module.png")
        p = subprocess.run([sys.executable, "-m", "certgrasp.render", self.result, "--png", out, "--views", "1",
                            "--size", "320x240"], capture_output=True, text=True, env=env, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stderr, r"^certgrasp render: wrote .* \(320x240 pixels, 4 regions, 4 contacts, view ")
        self.assertEqual(self.read_png(out).shape[:2], (240, 320))
        bad = self.path("module-bad.json")
        with open(bad, "w") as f:
            json.dump(dict(self.icr, contacts="2140"), f)
        p = subprocess.run([sys.executable, "-m", "certgrasp.render", bad, "--png", self.path("never.png")],
                           capture_output=True, text=True, env=env, timeout=600)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.count("\n"), 1, p.stderr)
        self.assertIn("contacts", p.stderr)
        self.assertFalse(os.path.exists(self.path("never.png")))

    def test_output_files(self):
        # python3 -m certgrasp.render checks its PNG as the library does (docs/robustness.md,
        # "Output files"): never an input (RESULT.json or the object it names), never a
        # directory; a symbolic link is written through, a device written, not replaced.
        import shutil
        import stat

        env = dict(os.environ, PYTHONPATH=PYTHON_DIR)

        def render(result, png):
            return subprocess.run([sys.executable, "-m", "certgrasp.render", result, "--png", png, "--views", "1",
                                   "--size", "200x150", "--quiet"], capture_output=True, text=True, env=env,
                                  timeout=600)

        work = tempfile.mkdtemp(dir=self.tmp.name)
        mesh = os.path.join(work, "box.off")
        shutil.copyfile(BOX, mesh)
        result = os.path.join(work, "r.json")
        with open(result, "w") as f:
            json.dump(dict(self.icr, mesh=mesh), f)
        with open(result, "rb") as f:
            result_bytes = f.read()
        with open(mesh, "rb") as f:
            mesh_bytes = f.read()
        for png, words in ((result, "same file as the input"), (os.path.join(work, ".", "box.off"), "same file as the input"),
                           (work, "is a directory"), (os.path.join(work, "no", "x.png"), "does not exist")):
            with self.subTest(png=png):
                p = render(result, png)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertTrue(p.stderr.startswith("certgrasp: error: "), p.stderr)
                self.assertIn(words, p.stderr)
        with open(result, "rb") as f:
            self.assertEqual(f.read(), result_bytes)
        with open(mesh, "rb") as f:
            self.assertEqual(f.read(), mesh_bytes)
        link = os.path.join(work, "latest.png")
        os.symlink("pictures.png", link)
        p = render(result, link)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.islink(link))
        self.assertEqual(self.read_png(os.path.join(work, "pictures.png")).shape[:2], (150, 200))
        p = render(result, "/dev/null")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(stat.S_ISCHR(os.lstat("/dev/null").st_mode))
        self.assertEqual(sorted(os.listdir(work)), ["box.off", "latest.png", "pictures.png", "r.json"])
        shutil.rmtree(work)


if __name__ == "__main__":
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"SKIP: {e.name} is not importable by {sys.executable} (install python3-matplotlib)")
        sys.exit(77)
    unittest.main(verbosity=2)
