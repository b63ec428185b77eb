"""A Jupyter notebook shows the Figure that certgrasp.render.render_regions returns.

Runs a three-cell notebook in a real IPython kernel (Debian's python3-ipykernel, driven by
python3-nbclient, the engine behind `jupyter nbconvert --execute`) and checks what the kernel
sent back for the last cell: a PNG (the inline backend's display of the Figure) with the size
asked for, and no file written anywhere. Exits 77 (skipped) when nbclient or ipykernel is
missing.
"""

import base64
import os
import struct
import sys
import tempfile
import unittest

try:
    import nbclient
    import nbformat
    import ipykernel  # noqa: F401  (the kernel nbclient starts)
except ImportError as e:  # pragma: no cover - depends on the machine
    print(f"skipped: {e} (Debian python3-nbclient and python3-ipykernel)")
    sys.exit(77)

PYTHON_DIR = os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build", "python"))
SOURCE_DIR = os.environ.get("CERTGRASP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


class NotebookTest(unittest.TestCase):
    def test_render_regions_is_displayed_inline(self):
        # Without any setup, and after `%matplotlib inline` (whose Figure display then applies).
        for setup in ("", "%matplotlib inline\n"):
            with self.subTest(setup=setup):
                self.run_notebook(setup)

    def run_notebook(self, setup):
        box = os.path.join(SOURCE_DIR, "data", "box.off")
        cells = [
            setup + f"import sys; sys.path.insert(0, {os.path.abspath(PYTHON_DIR)!r})\nimport certgrasp, certgrasp.render",
            f"obj = certgrasp.load_object({box!r})\n"
            "grasp = [2140, 2212, 2408, 2646]\n"
            "icr = certgrasp.independent_contact_regions(obj, grasp, certgrasp.hard_finger(mu='1/2'), alpha='1/2')",
            "certgrasp.render.render_regions(obj, grasp, icr.regions, size=(640, 480))",
        ]
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
        # IPython's profile and Jupyter's connection files go to a scratch directory, not $HOME.
        with tempfile.TemporaryDirectory() as d, tempfile.TemporaryDirectory() as home:
            saved = {k: os.environ.get(k) for k in ("IPYTHONDIR", "JUPYTER_RUNTIME_DIR")}
            os.environ.update(IPYTHONDIR=os.path.join(home, "ipython"), JUPYTER_RUNTIME_DIR=os.path.join(home, "run"))
            try:
                client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                                 resources={"metadata": {"path": d}})
                client.execute()
            finally:
                for k, v in saved.items():
                    if v is None:
                        os.environ.pop(k, None)
                    else:
                        os.environ[k] = v
            self.assertEqual(os.listdir(d), [], "the figure must not be written to a file")
        outputs = nb.cells[-1].outputs
        errors = [o for o in outputs if o.output_type == "error"]
        self.assertEqual(errors, [])
        pictures = [o for o in outputs if o.output_type in ("display_data", "execute_result") and "image/png" in o.data]
        self.assertEqual(len(pictures), 1, f"one inline picture expected, got {outputs}")
        png = base64.b64decode(pictures[0].data["image/png"])
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        width, height = struct.unpack(">II", png[16:24])
        # The size asked; the inline backend's display crops or grows it to the drawn area.
        self.assertLess(abs(width - 640), 640 // 4, (width, height))
        self.assertLess(abs(height - 480), 480 // 4, (width, height))


if __name__ == "__main__":
    unittest.main()
