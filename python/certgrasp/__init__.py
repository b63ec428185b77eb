"""certgrasp: certified force closure, Ferrari-Canny quality and independent contact regions in
exact arithmetic (thin bindings over the C++ library; see python/README.md).

The compiled extension is ``certgrasp._certgrasp``; every public name of it is re-exported here.
``certgrasp.render`` draws results with matplotlib (``python3 -m certgrasp.render RESULT.json
--png OUT.png``, the program behind ``certgrasp render``).
"""

from . import _certgrasp
from ._certgrasp import *  # noqa: F401,F403
from ._certgrasp import __version__  # noqa: F401

__all__ = [name for name in dir(_certgrasp) if not name.startswith("_")]
