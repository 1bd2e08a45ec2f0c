"""The one numba decorator of the kernels: ``njit(cache=True)``, without a cache if need be.

Numba refuses ``cache=True`` at decoration time when it finds no writable cache folder
(a read-only install with ``NUMBA_CACHE_DIR`` read-only too); the kernels are then compiled
in memory on first use, each time the process starts, instead of failing to import.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

__all__ = ["kernel"]


def kernel(func: Callable[..., Any]) -> Callable[..., Any]:
    """Compile ``func`` with numba (nopython, cached on disk where the cache is writable)."""
    import numba

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", numba.NumbaWarning)
            return numba.njit(cache=True)(func)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(cache=False)(func)
