"""Shared by the airspace tests: small ED-269 / ED-318 documents to start from."""

from __future__ import annotations

import copy
from typing import Any

CENTER = [-0.47, 51.47]
SQUARE = [[-0.471, 51.469], [-0.469, 51.469], [-0.469, 51.471], [-0.471, 51.471],
          [-0.471, 51.469]]


def ed269_volume(lower: Any = 0, upper: Any = 120, uom: str = "M", lref: str = "AGL",
                 uref: str = "AGL", shape: dict | None = None) -> dict:
    return {"uomDimensions": uom, "lowerLimit": lower, "lowerVerticalReference": lref,
            "upperLimit": upper, "upperVerticalReference": uref,
            "horizontalProjection": shape or {"type": "Polygon", "coordinates": [SQUARE]}}


def ed269_feature(identifier: str = "TST0001", restriction: str = "PROHIBITED", *,
                  volumes: list | None = None, applicability: list | None = None,
                  **extra: Any) -> dict:
    feature = {"identifier": identifier, "country": "XXX", "name": f"zone {identifier}",
               "type": "COMMON", "restriction": restriction, "message": "keep out",
               "applicability": applicability if applicability is not None
               else [{"permanent": "YES"}],
               "geometry": volumes or [ed269_volume()]}
    feature.update(extra)
    return feature


def ed269_doc(*features: dict) -> dict:
    return {"title": "test zones", "description": "made-up test data",
            "features": list(features) or [ed269_feature()]}


def ed318_feature(identifier: str = "TST0001", typ: str = "PROHIBITED", *,
                  geometry: dict | None = None, limited: list | None = None,
                  **extra: Any) -> dict:
    props = {"identifier": identifier, "country": "XXX",
             "name": [{"text": f"zone {identifier}", "lang": "en-GB"}], "type": typ,
             "variant": "COMMON", "message": [{"text": "keep out", "lang": "en-GB"}],
             "zoneAuthority": [{"purpose": "AUTHORIZATION"}]}
    if limited is not None:
        props["limitedApplicability"] = limited
    props.update(extra)
    geom = geometry or {"type": "Polygon", "coordinates": [SQUARE],
                        "layer": layer()}
    return {"type": "Feature", "properties": props, "geometry": geom}


def layer(lower: Any = 0, upper: Any = 120, uom: str = "m", lref: str = "AGL",
          uref: str = "AGL") -> dict:
    return {"upper": upper, "upperReference": uref, "lower": lower, "lowerReference": lref,
            "uom": uom}


def ed318_doc(*features: dict) -> dict:
    return {"type": "FeatureCollection", "name": "test zones",
            "metadata": {"description": [{"text": "made-up test data"}]},
            "features": list(features) or [ed318_feature()]}


def deep(value: Any) -> Any:
    return copy.deepcopy(value)
