"""Runs the command-line and Python snippets of docs/tutorial.md as they are written (CTest:
`tutorial`), in a temporary directory that has the source tree's data/, with `build/certgrasp`
and `build/python` replaced by the build's. Checks the values the tutorial states. Exits with 77
(CTest: skipped) when matplotlib is not importable (the snippets draw pictures).

Environment (set by python/CMakeLists.txt): CERTGRASP_PYTHON_DIR, CERTGRASP_CLI,
CERTGRASP_SOURCE_DIR.
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

SOURCE_DIR = os.environ.get(
    "CERTGRASP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
PYTHON_DIR = os.environ.get("CERTGRASP_PYTHON_DIR", os.path.join(SOURCE_DIR, "build", "python"))
CLI = os.environ.get("CERTGRASP_CLI", os.path.join(SOURCE_DIR, "build", "certgrasp"))
TUTORIAL = os.path.join(SOURCE_DIR, "docs", "tutorial.md")

CONTACTS = [31, 928, 1025, 2013]
REGION_SIZES = [100, 114, 101, 131]
Q = 0.3515651115720474  # as the tutorial prints it; compared to 1e-12 (last bits may move)


def tutorial():
    with open(TUTORIAL) as f:
        return f.read()


def cli_commands(text):
    """The indented `build/certgrasp ...` commands of the "Command line" section, with their
    continuation lines joined."""
    section = text.split("## Command line", 1)[1].split("\n## ", 1)[0]
    commands, current = [], None
    for line in section.splitlines():
        if line.startswith("    build/certgrasp "):
            current = line.strip()
        elif current is not None and line.startswith("        "):
            current += " " + line.strip()
        else:
            current = None
            continue
        if current.endswith("\\"):
            current = current[:-1].rstrip()
            continue
        commands.append(current)
        current = None
    return commands


class TutorialTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix=f"certgrasp-tutorial-{os.getpid()}-")
        self.dir = self.tmp.name
        os.symlink(os.path.join(SOURCE_DIR, "data"), os.path.join(self.dir, "data"))

    def tearDown(self):
        self.tmp.cleanup()

    def test_command_line(self):
        commands = cli_commands(tutorial())
        self.assertEqual([c.split()[1] for c in commands], ["grasp", "quality", "icr", "render"])
        outputs = []
        for c in commands:
            p = subprocess.run(["/bin/sh", "-c", c.replace("build/certgrasp", f"'{CLI}'", 1)], cwd=self.dir,
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, f"{c}: {p.stderr}")
            outputs.append(p)
        with open(os.path.join(self.dir, "grasp.json")) as f:
            self.assertEqual(json.load(f)["grasps"][0]["contacts"], CONTACTS)
        self.assertIn("status: interior", outputs[1].stdout)
        q = float(re.search(r"quality Q = (\S+)", outputs[1].stdout).group(1))
        self.assertAlmostEqual(q / Q, 1, delta=1e-12)
        self.assertIn(outputs[1].stdout.splitlines()[3].strip(), tutorial())  # the status line as shown
        with open(os.path.join(self.dir, "result.json")) as f:
            self.assertEqual(json.load(f)["region_sizes"], REGION_SIZES)
        self.assertIn("nominal regions " + " ".join(map(str, REGION_SIZES)), outputs[2].stderr)
        with open(os.path.join(self.dir, "regions.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_python(self):
        blocks = re.findall(r"```python\n(.*?)```", tutorial(), re.S)
        self.assertEqual(len(blocks), 1)
        code = blocks[0].replace('"build/python"', repr(PYTHON_DIR))
        p = subprocess.run([sys.executable, "-c", code], cwd=self.dir, capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        m = re.fullmatch(r"(\[.*?\]) interior (\S+) (\[.*\])", p.stdout.strip())
        self.assertIsNotNone(m, p.stdout)
        self.assertEqual(json.loads(m.group(1)), CONTACTS)
        self.assertEqual(json.loads(m.group(3)), REGION_SIZES)
        self.assertAlmostEqual(float(m.group(2)) / Q, 1, delta=1e-12)
        self.assertIn(f"prints `{CONTACTS} interior {Q!r} {REGION_SIZES}`", " ".join(tutorial().split()))
        with open(os.path.join(self.dir, "regions.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    try:
        import matplotlib  # noqa: F401
    except ImportError as e:
        print(f"SKIP: {e.name} is not importable by {sys.executable} (install python3-matplotlib)")
        sys.exit(77)
    unittest.main(verbosity=2)
