"""How the navigation-mesh kernels are compiled: numba when it is there, else plain Python.

``kernel`` compiles a function with numba (``cache=True``, no fast-math, so compiled and
plain Python give identical results) unless numba is missing or ``IGPATH_NO_NUMBA`` is set;
then it returns the function itself. ``inlined`` does the same for the functions on the
search's hot path, which numba then inlines into their callers (see there why).
"""

from __future__ import annotations

import os
from collections.abc import Callable

__all__ = ["JIT", "kernel", "inlined"]

try:  # numba is optional: the kernels are plain Python that numba can compile
    if os.environ.get("IGPATH_NO_NUMBA", "") not in ("", "0"):
        raise ImportError("disabled by IGPATH_NO_NUMBA")
    from numba import njit as _njit

    JIT = True
    # The kernels allocate nothing, so they need no reference counting: without it (numba's
    # ``_nrt=False``) the arrays passed between their functions cost nothing to hand on, where
    # counting their references took ~60 % of a query (measured by perf: 3x faster). Older or
    # newer numba without the flag gets the counted build (same results, slower).
    _FLAGS: dict = {"cache": True, "nogil": True}
    try:
        from numba.core.cpu import CPUTargetOptions

        if hasattr(CPUTargetOptions, "_nrt"):
            _FLAGS["_nrt"] = False
    except ImportError:  # pragma: no cover - depends on the numba version
        pass

    def kernel(f: Callable) -> Callable:
        """Compile ``f`` (see the module docstring)."""
        return _njit(**_FLAGS)(f)

    def inlined(f: Callable) -> Callable:
        """Compile ``f`` to be inlined (numba's ``inline="always"``) wherever it is called.

        The kernel's functions take the mesh and the search state as tuples of ~20 arrays;
        a call that LLVM does not inline passes each array's ~8 words one by one (~170
        arguments). Inlining the per-expansion functions made a query ~1.5x faster (10,000
        obstacles, same expansions) for ~9 s more of the one-time compilation (14 -> 23 s).
        """
        return _njit(inline="always", **_FLAGS)(f)
except ImportError:
    JIT = False

    def kernel(f: Callable) -> Callable:
        """Return ``f`` as it is: numba is not there (or switched off)."""
        return f

    inlined = kernel
