"""Which format a zone file is in, told by its content (``format=`` overrides)."""

from __future__ import annotations

import os
from enum import StrEnum
from typing import Any

from ..errors import InvalidInputError
from ..io.scenario_json import parse_json, read_text
from ..options import parse_option
from .ed269 import looks_like_ed269, parse_ed269
from .ed318 import looks_like_ed318, parse_ed318
from .zones import ZoneFile

__all__ = ["ZoneFormat", "detect_format", "parse_zones", "read_zones"]


class ZoneFormat(StrEnum):
    """The geozone formats igpath reads."""

    ED269 = "ed269"
    ED318 = "ed318"


def detect_format(data: Any) -> ZoneFormat:
    """Tell ED-318 (a GeoJSON FeatureCollection) from ED-269 (``features`` with list geometry).

    Parameters
    ----------
    data : Any
        Decoded JSON.

    Returns
    -------
    ZoneFormat

    Raises
    ------
    InvalidInputError
        If it is neither.

    Examples
    --------
    >>> detect_format({"type": "FeatureCollection", "features": []}).value
    'ed318'
    >>> detect_format({"title": "t", "features": [{"geometry": []}]}).value
    'ed269'
    """
    if looks_like_ed318(data):
        return ZoneFormat.ED318
    if looks_like_ed269(data):
        return ZoneFormat.ED269
    if isinstance(data, dict) and data.get("type") == "FeatureCollection":
        raise InvalidInputError(
            "not a geozone file: a GeoJSON FeatureCollection without ED-318 zones (no "
            "feature has an identifier or a layer); hand-drawn no-fly zones are planned with "
            "igpath plan, or pass format='ed318' (--format ed318) to read it as ED-318")
    raise InvalidInputError(
        "not a geozone file: expected ED-269 ({title, description, features[]} whose features "
        "have a geometry list) or ED-318 (a GeoJSON FeatureCollection of zones); pass format= "
        "(--format) to read it as one of them")


def parse_zones(data: Any, format: str | ZoneFormat | None = None) -> ZoneFile:
    """Read decoded JSON as ED-269 or ED-318 (detected by content unless ``format`` is given).

    Parameters
    ----------
    data : Any
        Decoded JSON.
    format : {"ed269", "ed318"}, optional
        Read as this format instead of detecting it.

    Returns
    -------
    ZoneFile

    Raises
    ------
    InvalidInputError
        Naming the feature and field at fault.
    """
    chosen = detect_format(data) if format is None else parse_option("format", format,
                                                                     ZoneFormat)
    return parse_ed269(data) if chosen is ZoneFormat.ED269 else parse_ed318(data)


def read_zones(path: str | os.PathLike[str],
               format: str | ZoneFormat | None = None) -> ZoneFile:
    """Read an ED-269 or ED-318 geozone file.

    Parameters
    ----------
    path : path-like
        The file (UTF-8 JSON).
    format : {"ed269", "ed318"}, optional
        Read as this format instead of detecting it.

    Returns
    -------
    ZoneFile

    Raises
    ------
    InvalidInputError
        If the file is missing, not JSON or not a valid geozone file; the message starts
        with the file's name and names the feature and field.
    """
    if format is not None:
        parse_option("format", format, ZoneFormat)  # a bad choice fails before reading
    data = parse_json(read_text(path), str(path))
    try:
        return parse_zones(data, format)
    except InvalidInputError as exc:
        raise InvalidInputError(f"{path}: {exc}") from None
    except RecursionError:
        raise InvalidInputError(f"{path}: nested too deeply") from None
