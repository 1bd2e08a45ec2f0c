"""Whether the compiled kernels are used: numba importable, and not turned off."""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from functools import lru_cache
from types import ModuleType

__all__ = ["available", "enabled", "use", "kernel_module"]

_state = {"on": os.environ.get("IGPATH_KERNELS", "1").strip().lower() not in ("0", "false",
                                                                             "no", "off")}


@lru_cache(maxsize=1)
def available() -> bool:
    """Return True if numba can be imported (the kernels can be compiled)."""
    try:
        import numba  # noqa: F401
    except Exception:  # pragma: no cover - numba missing or broken on this platform
        return False
    return True


def enabled() -> bool:
    """Return True if callers should use the kernels (available and not turned off)."""
    return _state["on"] and available()


@contextmanager
def use(flag: bool) -> Iterator[None]:
    """Turn the kernels on or off inside a ``with`` block (for benchmarks and tests).

    Parameters
    ----------
    flag : bool
        False makes every caller take its Shapely/GEOS path.

    Examples
    --------
    >>> from igpath import kernels
    >>> with kernels.use(False):
    ...     kernels.enabled()
    False
    """
    before = _state["on"]
    _state["on"] = bool(flag)
    try:
        yield
    finally:
        _state["on"] = before


_MODULES: dict[str, ModuleType] = {}


def kernel_module(name: str) -> ModuleType:
    """Return the kernels module ``name`` (``"pathcheck"``, ...), imported on first use.

    The kernel modules import numba, so callers import them only when the kernels run; the
    per-query cost after the first is one dictionary lookup (an import statement in a hot
    function costs several times more).
    """
    module = _MODULES.get(name)
    if module is None:
        module = _MODULES[name] = importlib.import_module(f"{__package__}.{name}")
    return module
