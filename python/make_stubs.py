"""Writes the type stubs of the package certgrasp (run by the build; python/CMakeLists.txt).

mypy's stubgen (Debian's python3-mypy) makes them from the built package; version 1.0 cannot read
a pybind11 signature with keyword-only arguments (``f(a: int, *, b: int = 1)``) and writes
``f(*args, **kwargs)`` for it, so those functions are written here from that same signature line
(defaults as ``...``, module prefixes dropped), with the typing and module imports they use.

    python3 make_stubs.py BUILD_PYTHON_DIR SCRATCH_DIR   (BUILD_PYTHON_DIR on sys.path)
"""
import ast
import os
import re
import shutil
import sys

TYPING = {"Any", "Callable", "Dict", "Iterable", "Iterator", "List", "Optional", "Sequence", "Set", "Tuple", "Union"}
PREFIX = "certgrasp._certgrasp."


def signature_stub(name, doc):
    """`def name(...) -> R: ...` from the first docstring line, or None."""
    first = (doc or "").split("\n", 1)[0].replace(PREFIX, "")
    if not first.startswith(name + "(") or ") -> " not in first:
        return None
    try:
        tree = ast.parse(f"def {first}: ...")
    except SyntaxError:
        return None
    f = tree.body[0]
    args = f.args
    args.defaults = [ast.Constant(value=...) for _ in args.defaults]
    args.kw_defaults = [None if d is None else ast.Constant(value=...) for d in args.kw_defaults]
    return ast.unparse(f)


def fix_annotations(text):
    """What pybind11 writes that is not a valid stub type: numpy.ndarray[T] (NDArray[T]),
    List[T[3]] for a std::array (List[T]), and `object` where a class has a method of that name
    (builtins.object, everywhere)."""
    text = re.sub(r"numpy\.ndarray\[([\w.]+)\]", r"numpy.typing.NDArray[\1]", text)
    text = re.sub(r"\[([\w.]+)\[\d+\]\]", r"[\1]", text)
    text = re.sub(r"(->\s*)object\b", r"\1builtins.object", text)
    return re.sub(r"(:\s*|\[|, )object\b(?!\s*[:(=])", r"\1builtins.object", text)


def names_used(code):
    tree = ast.parse(code)
    bare = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    modules = {n.value.id for n in ast.walk(tree) if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)}
    return bare, modules


def main():
    build, scratch = sys.argv[1], sys.argv[2]
    sys.path.insert(0, os.path.abspath(build))
    import certgrasp._certgrasp as module
    from mypy.stubgen import main as stubgen

    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    # stubgen leaves a .mypy_cache in the working directory: run it in the scratch directory
    # and remove that cache.
    scratch = os.path.abspath(scratch)
    os.chdir(scratch)
    stubgen(["-q", "-p", "certgrasp", "-o", scratch])
    shutil.rmtree(os.path.join(scratch, ".mypy_cache"), ignore_errors=True)
    path = os.path.join(scratch, "certgrasp", "_certgrasp.pyi")
    with open(path) as f:
        lines = f.read().split("\n")
    written = []
    for i, line in enumerate(lines):
        m = re.match(r"def (\w+)\(\*args, \*\*kwargs\) -> Any: \.\.\.$", line)
        if m and hasattr(module, m.group(1)):
            stub = signature_stub(m.group(1), getattr(module, m.group(1)).__doc__)
            if stub:
                lines[i] = stub
                written.append(stub)
    with open(path, "w") as f:
        f.write(with_imports(fix_annotations("\n".join(lines))))
    # The pure-Python modules' stubs: stubgen writes Union and Optional without importing them.
    for name in sorted(os.listdir(os.path.join(scratch, "certgrasp"))):
        other = os.path.join(scratch, "certgrasp", name)
        if name.endswith(".pyi") and name != "_certgrasp.pyi":
            with open(other) as f:
                text = f.read()
            with open(other, "w") as f:
                f.write(with_imports(text))


def with_imports(text):
    """`text` with the typing names and modules it uses imported at the top."""
    bare, modules = names_used(text)
    have_typing = set()
    for line in text.split("\n"):
        m = re.match(r"from typing import (.*)$", line)
        if m:
            have_typing |= {x.strip() for x in m.group(1).split(",")}
    header = []
    missing_typing = sorted((bare & TYPING) - have_typing)
    if missing_typing:
        header.append("from typing import " + ", ".join(missing_typing))
    for mod in sorted(modules | ({"numpy.typing"} if "numpy.typing." in text else set())):
        if not re.search(rf"^import {re.escape(mod)}$", text, re.M):
            header.append(f"import {mod}")
    return "\n".join(header + [text]) if header else text

if __name__ == "__main__":
    main()
