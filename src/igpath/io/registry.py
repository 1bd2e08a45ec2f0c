"""The format registry: output writers found by file suffix, scenario readers by suffix or content.

Like the planner registry (:mod:`igpath.planning.registry`): each format is one module in
:mod:`igpath.io.formats` with one decorator, and :mod:`igpath.io.formats.builtin` holds one
import line per format. The registry loads them itself the first time it is asked, so
``igpath.io.write_output("x.plan", ...)`` works with nothing else imported.

A writer declares whether it needs a geographic scenario (``geographic=True``: the mission
and map formats, which need lon/lat). A reader declares the suffixes it reads, whether it
yields a geographic scenario, and, when several readers share a suffix (an ED-269 file and a
native scenario are both ``.json``), a ``claims`` test on the decoded JSON.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError

if TYPE_CHECKING:  # results imports nothing from here, so this is no cycle
    from .results import PlanOutput

__all__ = [
    "WriterSpec",
    "ReaderSpec",
    "WRITERS",
    "READERS",
    "register_writer",
    "register_reader",
    "available_outputs",
    "writer_for",
    "check_output",
    "write_output",
    "reader_for",
    "read_input",
]

Writer = Callable[[str | os.PathLike[str], "PlanOutput"], None]
Reader = Callable[[str | os.PathLike[str]], Any]


@dataclass(frozen=True)
class WriterSpec:
    """An output format: its suffix, its writer and whether it needs lon/lat."""

    suffix: str
    write: Writer
    geographic: bool
    description: str


@dataclass(frozen=True)
class ReaderSpec:
    """A scenario format: its name, suffixes, reader and whether it is geographic."""

    name: str
    suffixes: tuple[str, ...]
    read: Reader
    geographic: bool
    claims: Callable[[Any], bool] | None = None


#: Output suffix → writer.
WRITERS: dict[str, WriterSpec] = {}
#: Format name → reader, in registration order.
READERS: dict[str, ReaderSpec] = {}
#: The reader of a file whose suffix no reader names (igpath has always read those as JSON).
FALLBACK_READER = "scenario-json"


def register_writer(suffix: str, *, geographic: bool = False,
                    description: str = "") -> Callable[[Writer], Writer]:
    """Register the decorated function as the writer of files ending in ``suffix``.

    Parameters
    ----------
    suffix : str
        E.g. ``".plan"`` (lower case, with the dot).
    geographic : bool
        True when the format needs a geographic (lon/lat) plan.
    description : str
        One line for ``--help`` and error messages.
    """

    def deco(fn: Writer) -> Writer:
        summary = description or ((fn.__doc__ or "").strip().splitlines() or [""])[0]
        WRITERS[suffix] = WriterSpec(suffix, fn, geographic, summary)
        return fn

    return deco


def register_reader(name: str, suffixes: tuple[str, ...], *, geographic: bool,
                    claims: Callable[[Any], bool] | None = None) -> Callable[[Reader], Reader]:
    """Register the decorated function as a reader of scenario files.

    Parameters
    ----------
    name : str
        The format's name (what a ``--format`` option would take).
    suffixes : tuple of str
        File suffixes it reads, lower case with the dot.
    geographic : bool
        True when it returns a geographic scenario (zones in lon/lat).
    claims : callable, optional
        ``claims(decoded_json) -> bool``, asked when several readers share a suffix; the
        reader without one is the default for its suffixes.
    """

    def deco(fn: Reader) -> Reader:
        READERS[name] = ReaderSpec(name, tuple(suffixes), fn, geographic, claims)
        return fn

    return deco


def _load_builtin() -> None:
    # Importing the format modules registers them; done lazily to keep imports acyclic.
    from .formats import builtin  # noqa: F401


def available_outputs() -> list[str]:
    """Return the registered output suffixes, sorted."""
    _load_builtin()
    return sorted(WRITERS)


def writer_for(path: str | os.PathLike[str]) -> WriterSpec:
    """Return the writer for ``path``'s suffix, or raise an error listing the suffixes."""
    _load_builtin()
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        listed = ", ".join(sorted(WRITERS))
        raise InvalidInputError(f"{path}: unknown output suffix {suffix!r}; choose one of {listed}")
    return WRITERS[suffix]


def check_output(path: str | os.PathLike[str], *, geographic: bool) -> WriterSpec:
    """Check an output path before planning, so that no file is left half done.

    Parameters
    ----------
    path : path-like
        The destination.
    geographic : bool
        Whether the plan will be geographic.

    Returns
    -------
    WriterSpec

    Raises
    ------
    InvalidInputError
        On an unknown suffix, a geographic format for a plan in plain coordinates, or a
        folder that does not exist.
    """
    spec = writer_for(path)
    if spec.geographic and not geographic:
        raise InvalidInputError(f"{path}: {spec.suffix} output needs a geographic scenario "
                                "(a .geojson input)")
    if not Path(path).resolve().parent.is_dir():
        raise InvalidInputError(f"{path}: the folder does not exist")
    return spec


def write_output(path: str | os.PathLike[str], output: PlanOutput) -> None:
    """Write ``output`` in the format its suffix names.

    Parameters
    ----------
    path : path-like
        Destination; its suffix picks the writer.
    output : PlanOutput
        What to write.

    Raises
    ------
    InvalidInputError
        If no writer is registered for the suffix, or it needs a geographic plan and
        ``output.geo`` is None.
    """
    spec = writer_for(path)
    if spec.geographic and output.geo is None:
        raise InvalidInputError(f"{path}: {spec.suffix} files need a geographic scenario "
                                "(a .geojson input)")
    spec.write(path, output)


def reader_for(path: str | os.PathLike[str], format: str | None = None) -> ReaderSpec:
    """Return the reader for a scenario file: by ``format``, else by suffix, else by content.

    Parameters
    ----------
    path : path-like
        The scenario file.
    format : str, optional
        A registered format name, overriding detection.

    Returns
    -------
    ReaderSpec

    Raises
    ------
    InvalidInputError
        On an unknown format name. A suffix no reader names is read by
        :data:`FALLBACK_READER`.
    """
    from ..options import check_choice

    _load_builtin()
    if format is not None:
        return READERS[check_choice("format", format, list(READERS))]
    suffix = Path(path).suffix.lower()
    candidates = [r for r in READERS.values() if suffix in r.suffixes]
    if not candidates:
        candidates = [READERS[FALLBACK_READER]]
    default = next((r for r in candidates if r.claims is None), candidates[0])
    claimers = [r for r in candidates if r.claims is not None]
    if not claimers:
        return default
    from .scenario_json import parse_json, read_text

    try:
        data = parse_json(read_text(path), str(path))
    except InvalidInputError:
        return default  # its reader gives the error
    return next((r for r in claimers if r.claims(data)), default)


def read_input(path: str | os.PathLike[str], format: str | None = None) -> Any:
    """Read a scenario file with the reader :func:`reader_for` picks.

    Returns
    -------
    Scenario or GeoScenario
        What that reader returns.
    """
    return reader_for(path, format).read(path)
