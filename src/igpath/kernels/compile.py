"""The one numba decorator of the kernels: ``njit(cache=True)``, without a cache if need be.

Numba refuses ``cache=True`` at decoration time when it finds no writable cache folder
(a read-only install with ``NUMBA_CACHE_DIR`` read-only too); the kernels are then compiled
in memory on first use, each time the process starts, instead of failing to import.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

__all__ = ["kernel", "leaf_kernel"]


def kernel(func: Callable[..., Any]) -> Callable[..., Any]:
    """Compile ``func`` with numba (nopython, cached on disk where the cache is writable)."""
    import numba

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", numba.NumbaWarning)
            return numba.njit(cache=True)(func)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(cache=False)(func)


def leaf_kernel(func: Callable[..., Any]) -> Callable[..., Any]:
    """Compile ``func`` as :func:`kernel` does, without numba's reference counting.

    For kernels that allocate no arrays (and call only such kernels): numba then treats
    their array arguments as borrowed, so a call from another kernel costs a few
    nanoseconds instead of the hundred or so that counting the arrays' references took,
    and the compiler can inline it. Same operations, same results. A numba without the
    option compiles it as :func:`kernel` does.
    """
    import numba

    if not _knows_nrt_option():
        return kernel(func)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", numba.NumbaWarning)
            return numba.njit(cache=True, _nrt=False)(func)
    except RuntimeError:  # no writable cache folder (see kernel)
        return numba.njit(cache=False, _nrt=False)(func)


def _knows_nrt_option() -> bool:
    """Return True if this numba takes the (private) ``_nrt`` option; it checks on first call."""
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:  # pragma: no cover - numba reorganised
        return False
    return hasattr(CPUTargetOptions, "_nrt")
