"""certgrasp: certified force closure, Ferrari-Canny quality and independent contact regions in
exact arithmetic (thin bindings over the C++ library; see python/README.md).

The compiled extension is ``certgrasp._certgrasp``; every public name of it is re-exported here.
Its functions are re-exported with a signature (``inspect.signature``, ``help``) read from the
first line of their docstring, which pybind11 writes. ``certgrasp.render`` draws results with
matplotlib (``python3 -m certgrasp.render RESULT.json --png OUT.png``, the program behind
``certgrasp render``).
"""

import ast as _ast
import functools as _functools
import inspect as _inspect
import types as _types

from . import _certgrasp
from ._certgrasp import *  # noqa: F401,F403
from ._certgrasp import __version__  # noqa: F401

__all__ = [name for name in dir(_certgrasp) if not name.startswith("_")]


class _Default:
    """A default value that is not a Python literal, shown as pybind11 wrote it."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return self.text


def _signature(function):
    """The inspect.Signature of a pybind11 function from its docstring's first line
    ``name(a: T, b: U = 1, *, c: V = 'x') -> R``; None when that line does not parse."""
    first = (function.__doc__ or "").split("\n", 1)[0]
    prefix = function.__name__ + "("
    if not first.startswith(prefix) or ") -> " not in first:
        return None
    params = first[len(prefix):first.rindex(") -> ")]
    try:
        args = _ast.parse(f"def f({params}): pass").body[0].args
    except SyntaxError:
        return None

    def default(node):
        try:
            return _ast.literal_eval(node)
        except ValueError:
            return _Default(_ast.unparse(node))

    P = _inspect.Parameter
    out = []
    positional = args.posonlyargs + args.args
    first_default = len(positional) - len(args.defaults)
    for i, a in enumerate(positional):
        kind = P.POSITIONAL_ONLY if i < len(args.posonlyargs) else P.POSITIONAL_OR_KEYWORD
        value = default(args.defaults[i - first_default]) if i >= first_default else P.empty
        out.append(P(a.arg, kind, default=value))
    if args.vararg:
        out.append(P(args.vararg.arg, P.VAR_POSITIONAL))
    for a, d in zip(args.kwonlyargs, args.kw_defaults):
        out.append(P(a.arg, P.KEYWORD_ONLY, default=P.empty if d is None else default(d)))
    if args.kwarg:
        out.append(P(args.kwarg.arg, P.VAR_KEYWORD))
    return _inspect.Signature(out)


def _with_signature(function):
    signature = _signature(function)
    if signature is None:
        return function

    @_functools.wraps(function)
    def call(*args, **kwargs):
        return function(*args, **kwargs)

    call.__signature__ = signature
    return call


for _name in __all__:
    _value = getattr(_certgrasp, _name)
    if isinstance(_value, _types.BuiltinFunctionType):
        globals()[_name] = _with_signature(_value)
del _name, _value
