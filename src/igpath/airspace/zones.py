"""The neutral zone model: what an ED-269 or ED-318 geozone says, in one shape.

A :class:`GeoZone` is one published zone (a feature): its identifier, name, restriction,
message, when it applies (:mod:`igpath.airspace.schedule`) and its volumes. A
:class:`ZoneVolume` is one horizontal shape (a lon/lat polygon with holes, or a circle) with
a lower and an upper :class:`Limit`, already in metres (feet converted on reading) and in
their published reference (AGL, AMSL or WGS84). What the limits mean for a flight (relative
to home) is decided by :mod:`igpath.airspace.selection`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from .circles import DEFAULT_TOLERANCE_M, circle_polygon
from .schedule import Applicability

__all__ = ["Restriction", "VerticalReference", "Limit", "ZoneVolume", "GeoZone", "ZoneFile",
           "FEET_M"]

#: One international foot, metres (exact by definition).
FEET_M = 0.3048


class Restriction(StrEnum):
    """What a zone restricts (ED-269 ``restriction``, ED-318 ``type``).

    ED-318 spells ``REQ_AUTHORIZATION`` with a z; both spellings read as
    :attr:`REQ_AUTHORISATION`.
    """

    PROHIBITED = "PROHIBITED"
    REQ_AUTHORISATION = "REQ_AUTHORISATION"
    CONDITIONAL = "CONDITIONAL"
    NO_RESTRICTION = "NO_RESTRICTION"

    @classmethod
    def parse(cls, value: Any, what: str) -> Restriction:
        """Read a restriction, accepting either spelling and any letter case.

        Parameters
        ----------
        value : Any
            The published value.
        what : str
            How to name the field in a message.

        Returns
        -------
        Restriction

        Raises
        ------
        InvalidInputError
            If ``value`` is not one of the restrictions.

        Examples
        --------
        >>> Restriction.parse("req_authorization", "type").name
        'REQ_AUTHORISATION'
        """
        if isinstance(value, str):
            text = value.strip().upper().replace("AUTHORIZATION", "AUTHORISATION")
            if text in cls.__members__:
                return cls[text]
        listed = ", ".join(m.value for m in cls)
        raise InvalidInputError(f"{what}: {value!r:.60} is not a restriction; expected one of "
                                f"{listed} (REQ_AUTHORIZATION is accepted too)")


class VerticalReference(StrEnum):
    """The surface a limit is measured from: ground, mean sea level, or the WGS 84 ellipsoid."""

    AGL = "AGL"
    AMSL = "AMSL"
    WGS84 = "WGS84"


@dataclass(frozen=True)
class Limit:
    """A lower or upper limit of a volume, in metres above its reference.

    Attributes
    ----------
    value_m : float
        Metres above the reference; ``inf`` for an upper limit that is not bounded.
    reference : VerticalReference
        AGL, AMSL or WGS84.
    published : str
        The limit as published (value, unit and reference), for messages.
    """

    value_m: float
    reference: VerticalReference
    published: str = ""

    def __str__(self) -> str:
        if math.isinf(self.value_m):
            return "unlimited"
        return f"{self.value_m:g} m {self.reference.value}"


@dataclass(frozen=True, eq=False)
class ZoneVolume:
    """One volume of a zone: a horizontal shape between two limits.

    Exactly one of ``exterior`` (a polygon) and ``center`` (a circle) is set.

    Attributes
    ----------
    lower, upper : Limit
        The floor and the ceiling.
    exterior : numpy.ndarray or None
        The polygon's outer ring, (lon, lat) degrees, shape (N, 2), not closed, repeated
        consecutive vertices removed.
    holes : tuple of numpy.ndarray
        Its inner rings, the same way.
    center : numpy.ndarray or None
        The circle's centre, (lon, lat) degrees.
    radius_m : float or None
        The circle's radius, metres (geodesic, > 0).
    """

    lower: Limit
    upper: Limit
    exterior: np.ndarray | None = None
    holes: tuple[np.ndarray, ...] = ()
    center: np.ndarray | None = None
    radius_m: float | None = None

    def __post_init__(self) -> None:
        if (self.exterior is None) == (self.center is None):
            raise InvalidInputError("a volume is either a polygon or a circle")

    @property
    def is_circle(self) -> bool:
        """True for a circle (``center`` and ``radius_m``), False for a polygon."""
        return self.center is not None

    def footprint(self, tolerance_m: float = DEFAULT_TOLERANCE_M) -> list[np.ndarray]:
        """Return the horizontal shape as lon/lat rings: the exterior, then the holes.

        A circle becomes a polygon that *contains* it (every edge outside the circle, at
        most about ``tolerance_m`` beyond it), so a clearance kept from the polygon is kept
        from the circle; see :func:`~igpath.airspace.circles.circle_polygon`.

        Parameters
        ----------
        tolerance_m : float
            For a circle: how far (metres) the polygon's edges may lie outside it.

        Returns
        -------
        list of numpy.ndarray
            Rings of (lon, lat) degrees, shape (N, 2) each, not closed.
        """
        if self.center is not None:
            assert self.radius_m is not None
            return [circle_polygon(self.center, self.radius_m, tolerance_m=tolerance_m)]
        assert self.exterior is not None
        return [self.exterior, *self.holes]

    def describe(self) -> str:
        """``circle r=500 m, 0 m AGL to 120 m AGL`` — the volume in a few words."""
        if self.center is not None:
            shape = (f"circle r={self.radius_m:g} m at ({self.center[0]:.6f}, "
                     f"{self.center[1]:.6f})")
        else:
            assert self.exterior is not None
            shape = f"polygon of {len(self.exterior)} vertices" + (
                f" and {len(self.holes)} hole(s)" if self.holes else "")
        return f"{shape}, {self.lower} to {self.upper}"


@dataclass(frozen=True, eq=False)
class GeoZone:
    """One published zone (an ED-269 or ED-318 feature).

    Attributes
    ----------
    index : int
        The feature's index in its file.
    identifier : str
        As published (may repeat in untidy files; see ``key``).
    name : str
        As published; made unique within a file (``" (2)"`` appended to a repeat).
    restriction : Restriction
        What the zone restricts.
    volumes : tuple of ZoneVolume
        At least one.
    applicability : tuple of Applicability
        When the zone applies; empty means always.
    message : str
        The published message for pilots, if any.
    key : str
        Unique within the file: the identifier, or ``identifier#k`` for its k-th repeat.
    source : str
        ``"ed269"`` or ``"ed318"``.
    published_type : str
        The restriction as published (ED-318's ``USPACE``, say, reads as
        REQ_AUTHORISATION and keeps its name here).
    properties : dict
        Other published fields igpath keeps but does not interpret (``uSpaceClass`` as a
        tuple of strings, ``reason``, ``country`` ...).
    notes : tuple of str
        What was tidied on reading (repeated vertices removed, an identifier longer than
        the format allows ...).
    """

    index: int
    identifier: str
    name: str
    restriction: Restriction
    volumes: tuple[ZoneVolume, ...]
    applicability: tuple[Applicability, ...] = ()
    message: str = ""
    key: str = ""
    source: str = ""
    published_type: str = ""
    properties: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """``feature 3 (EGTEST1 'Test park')`` — how messages name the zone."""
        inner = self.key or self.identifier
        if self.name:
            inner = f"{inner} {self.name!r}" if inner else repr(self.name)
        return f"feature {self.index}" + (f" ({inner})" if inner else "")


@dataclass(frozen=True)
class ZoneFile:
    """The zones of one file.

    Attributes
    ----------
    zones : list of GeoZone
        In feature order.
    format : str
        ``"ed269"`` or ``"ed318"``.
    title : str
        The file's title (ED-269 ``title``, ED-318 ``name``).
    description : str
        The file's description, if any.
    """

    zones: list[GeoZone]
    format: str
    title: str = ""
    description: str = ""
