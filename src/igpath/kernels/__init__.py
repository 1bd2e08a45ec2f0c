"""Compiled (numba) kernels for the hot loops, each decided by certified floating point.

Every kernel answers only where a floating-point error bound proves the answer; where it
cannot, it says so and the caller asks GEOS's exact predicate, as the code did before. So the
answers are the same with or without the kernels; only the time differs.

Numba is a dependency, but the library does not need it to be right: when it cannot be
imported (or ``IGPATH_KERNELS=0`` is set, or :func:`use` turns the kernels off), every caller
takes its Shapely/GEOS path.
"""

from __future__ import annotations

from .switch import available, enabled, kernel_module, use

__all__ = ["available", "enabled", "use", "kernel_module"]
