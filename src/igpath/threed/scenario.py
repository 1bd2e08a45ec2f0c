"""The native JSON scenario in 3-D: prisms, a band, and (x, y, z) ends.

A scenario file is 3-D when it has ``"prisms"`` or ``"band"``, or a 3-D ``"start"``::

    {"start": [x, y, z], "goal": [x, y, z]  (or "goals": [[x, y, z], ...]),
     "prisms": [{"footprint": [[x, y], ...], "bottom": 0, "top": 30}, ...],
     "obstacles": [[[x, y], ...], ...],
     "band": [lo, hi], "clearance": 0.5, "vertical_clearance": 0.5,
     "bounds": [xmin, ymin, xmax, ymax]}

A prism's ``bottom`` or ``top`` left out (or ``null``) is unlimited (JSON has no infinity);
``obstacles`` are prisms of unlimited height, numbered after the ``prisms``. Everything but
``start`` and ``goal``/``goals`` is optional.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from .model import as_point3
from .prism import Prism, as_altitude

if TYPE_CHECKING:
    from .front import Environment3D

__all__ = ["Scenario3D", "is_3d_scenario"]

_KNOWN = {"start", "goal", "goals", "prisms", "obstacles", "band", "clearance",
          "vertical_clearance", "bounds", "name"}


def is_3d_scenario(data: Any) -> bool:
    """Return True if decoded scenario JSON describes a 3-D problem."""
    if not isinstance(data, Mapping):
        return False
    if "prisms" in data or "band" in data or "vertical_clearance" in data:
        return True
    start = data.get("start")
    return isinstance(start, list) and len(start) == 3


@dataclass
class Scenario3D:
    """A 3-D planning problem as read from JSON (checked when it is planned)."""

    prisms: list[Prism]
    start: np.ndarray
    goals: list[np.ndarray]
    band: tuple[float, float] | None = None
    clearance: float | None = None
    vertical_clearance: float | None = None
    bounds: list[float] | None = None
    name: str = ""

    @classmethod
    def from_dict(cls, data: Any) -> Scenario3D:
        """Read a scenario from decoded JSON.

        Raises
        ------
        InvalidInputError
            Naming the key (and prism or goal index) at fault.
        """
        if not isinstance(data, Mapping):
            raise InvalidInputError(f"scenario: expected a JSON object, got {type(data).__name__}")
        unknown = sorted(set(data) - _KNOWN)
        if unknown:
            raise InvalidInputError(f"scenario: unknown key {unknown[0]!r} in a 3-D scenario")
        if "start" not in data:
            raise InvalidInputError("scenario: missing 'start'")
        start = as_point3(data["start"], "start")
        if ("goal" in data) == ("goals" in data):
            raise InvalidInputError("scenario: give either 'goal' or 'goals'")
        if "goal" in data:
            goals = [as_point3(data["goal"], "goal")]
        else:
            raw = data["goals"]
            if not isinstance(raw, list) or not raw:
                raise InvalidInputError("goals: expected a non-empty list of [x, y, z] points")
            goals = [as_point3(g, f"goal {i}") for i, g in enumerate(raw)]
        prisms = [_prism(i, p) for i, p in enumerate(_list(data, "prisms"))]
        prisms += [Prism(o) for o in _list(data, "obstacles")]
        band = None
        if data.get("band") is not None:
            raw = data["band"]
            if not isinstance(raw, list) or len(raw) != 2:
                raise InvalidInputError(f"band: expected [lo, hi], got {raw!r}")
            band = (as_altitude(raw[0], "band: lo", allow_inf=False),
                    as_altitude(raw[1], "band: hi", allow_inf=False))
        clearance = _optional_number(data, "clearance")
        beta = _optional_number(data, "vertical_clearance")
        bounds = data.get("bounds")
        name = data.get("name", "")
        if not isinstance(name, str):
            raise InvalidInputError("name: expected a string")
        return cls(prisms, start, goals, band, clearance, beta, bounds, name)


    def environment(self, clearance: float | None = None,
                    vertical_clearance: float | None = None,
                    band: tuple[float, float] | None = None) -> Environment3D:
        """Return the :class:`~igpath.Environment3D` of this scenario.

        Parameters
        ----------
        clearance, vertical_clearance, band : optional
            Override the scenario's own values (a command line's options); the clearance
            defaults to the scenario's, else :data:`~igpath.options.DEFAULT_CLEARANCE`.

        Returns
        -------
        Environment3D
        """
        from ..options import DEFAULT_CLEARANCE
        from .front import Environment3D

        alpha = next(c for c in (clearance, self.clearance, DEFAULT_CLEARANCE) if c is not None)
        beta = vertical_clearance if vertical_clearance is not None else \
            self.vertical_clearance
        return Environment3D(self.prisms, band=band or self.band, clearance=alpha,
                             vertical_clearance=beta, bounds=self.bounds)


def _list(data: Mapping, key: str) -> list:
    value = data.get(key, [])
    if not isinstance(value, list):
        raise InvalidInputError(f"{key}: expected a list")
    return value


def _prism(index: int, item: Any) -> Prism:
    what = f"prism {index}"
    if not isinstance(item, Mapping) or "footprint" not in item:
        raise InvalidInputError(f"{what}: expected an object with a 'footprint'")
    extra = sorted(set(item) - {"footprint", "bottom", "top", "name"})
    if extra:
        raise InvalidInputError(f"{what}: unknown key {extra[0]!r}")
    bottom = item.get("bottom")
    top = item.get("top")
    bottom = -math.inf if bottom is None else as_altitude(bottom, f"{what}: bottom",
                                                          allow_inf=False)
    top = math.inf if top is None else as_altitude(top, f"{what}: top", allow_inf=False)
    if not bottom < top:
        raise InvalidInputError(f"{what}: bottom ({bottom:g}) must be below top ({top:g})")
    return Prism(item["footprint"], bottom, top)


def _optional_number(data: Mapping, key: str) -> float | None:
    value = data.get(key)
    if value is None:
        return None
    return as_altitude(value, key, allow_inf=False)
