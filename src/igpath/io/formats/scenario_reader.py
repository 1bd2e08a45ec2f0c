"""Reader: the native JSON scenario (obstacles in plain coordinates)."""

from __future__ import annotations

import os

from ...scenario import Scenario
from ..registry import register_reader
from ..scenario_json import read_scenario

__all__ = ["read_native_scenario"]


@register_reader("scenario-json", (".json",), geographic=False)
def read_native_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a native scenario file (see :func:`igpath.io.scenario_json.read_scenario`)."""
    return read_scenario(path)
