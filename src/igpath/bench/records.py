"""Shared pieces of the benchmarks: the methods compared, provenance, CSV I/O, progress bar."""

from __future__ import annotations

import csv
import io
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..environment import Environment
from ..errors import InvalidInputError
from ..io.atomic import write_atomic
from ..planning.base import PlanResult
from ..planning.registry import available_methods

__all__ = [
    "MethodSpec",
    "benchmark_methods",
    "prepare_run",
    "provenance",
    "write_csv",
    "read_csv",
    "Progress",
    "time_method",
    "Timed",
    "path_to_text",
    "path_from_text",
]


@dataclass(frozen=True)
class MethodSpec:
    """One column of the comparison: a label, a registered method and its options."""

    label: str
    method: str
    options: dict[str, Any] = field(default_factory=dict)


def benchmark_methods() -> tuple[list[MethodSpec], list[str]]:
    """Return the methods the paper's comparison needs that are registered, and notes.

    Returns
    -------
    methods : list of MethodSpec
        ``traditional``, ``igp``, ``astar`` at resolution 1 and 0.25, ``visgraph`` (the exact
        optimum) — those registered.
    notes : list of str
        One line per method left out (not registered in this installation).
    """
    wanted = [
        MethodSpec("traditional", "traditional"),
        MethodSpec("igp", "igp"),
        MethodSpec("astar-1", "astar", {"resolution": 1.0}),
        MethodSpec("astar-0.25", "astar", {"resolution": 0.25}),
        MethodSpec("visgraph", "visgraph"),
    ]
    registered = set(available_methods())
    methods = [m for m in wanted if m.method in registered]
    notes = [f"method {m.method!r} is not registered here: {m.label} skipped"
             + ("; no ratio to the optimum" if m.method == "visgraph" else "")
             for m in wanted if m.method not in registered]
    return methods, notes


def prepare_run(out: str | Path, repeats: int | None, default: int) -> tuple[Path, int]:
    """Create the output folder and settle the repeat count (``default`` when None).

    Parameters
    ----------
    out : path-like
        The run's output folder (created if missing).
    repeats : int or None
        Repeats asked for.
    default : int
        Repeats when none were asked for.

    Returns
    -------
    pathlib.Path, int
        The folder and the repeat count.

    Raises
    ------
    InvalidInputError
        If the repeat count is below 1.
    """
    from ..errors import InvalidInputError

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    repeats = default if repeats is None else repeats
    if repeats < 1:
        raise InvalidInputError(f"repeats: must be >= 1, got {repeats!r}")
    return folder, repeats


def provenance(**extra: Any) -> dict[str, str]:
    """Versions, host and time of a benchmark run, plus ``extra`` (seed, repeats, ...)."""
    import numpy
    import shapely

    from .. import __version__

    info = {
        "igpath": __version__,
        "numpy": numpy.__version__,
        "shapely": shapely.__version__,
        "geos": shapely.geos_version_string,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "host": platform.node(),
        "processor": platform.processor() or platform.machine(),
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "cpus": str(os.cpu_count()),
        "revision": _revision(),
        "command": " ".join(["igpath" if i == 0 else a for i, a in enumerate(sys.argv)]),
        "load_average": " ".join(f"{v:.2f}" for v in os.getloadavg())
        if hasattr(os, "getloadavg") else "n/a",
    }
    info.update({k: str(v) for k, v in extra.items()})
    return info


def _revision() -> str:
    """Return the git revision of the igpath source when it runs from a checkout."""
    import subprocess

    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "-C", str(here), "describe", "--always", "--dirty"],
                             capture_output=True, text=True, timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return "n/a"
    return out.stdout.strip() or "n/a"


def write_csv(path: str | Path, header: dict[str, str], rows: Sequence[dict[str, Any]],
              columns: Sequence[str]) -> None:
    """Write rows as CSV after ``# key: value`` provenance lines (atomically)."""
    buffer = io.StringIO()
    for key, value in header.items():
        buffer.write(f"# {key}: {value}\n")
    writer = csv.DictWriter(buffer, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _fmt(row.get(k, "")) for k in columns})
    write_atomic(path, buffer.getvalue())


def _fmt(value: Any) -> Any:
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return value


def read_csv(path: str | Path) -> tuple[dict[str, str], list[dict[str, str]]]:
    """Read a benchmark CSV: its provenance header and its rows (values as strings).

    Parameters
    ----------
    path : path-like
        The CSV written by a benchmark.

    Returns
    -------
    header : dict
        The ``# key: value`` lines.
    rows : list of dict

    Raises
    ------
    InvalidInputError
        If the file is missing or has no data rows.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such file (run the benchmark first)") from None
    header: dict[str, str] = {}
    body = []
    for line in text.splitlines():
        if line.startswith("# "):
            key, _, value = line[2:].partition(": ")
            header[key] = value
        elif line.strip():
            body.append(line)
    rows = list(csv.DictReader(body))
    if not rows:
        raise InvalidInputError(f"{path}: no results in the file")
    return header, rows


class Progress:
    """A one-line progress bar on a terminal (stderr); occasional plain lines otherwise.

    Parameters
    ----------
    total : int
        Steps expected.
    stream : file, optional
        Where to draw (default ``sys.stderr``).
    width : int
        Characters of the bar.
    """

    def __init__(self, total: int, stream: TextIO | None = None, width: int = 30) -> None:
        self.total = max(total, 1)
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.done = 0
        self._t0 = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_tenth = -1

    def step(self, label: str = "") -> None:
        """Count one step done and redraw."""
        self.done += 1
        frac = min(self.done / self.total, 1.0)
        elapsed = time.perf_counter() - self._t0
        eta = elapsed / frac - elapsed if frac > 0 else 0.0
        filled = int(round(frac * self.width))
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                f"{elapsed:5.0f} s, ~{eta:4.0f} s left  {label}")
        if self._tty:
            self.stream.write("\r" + line[:110].ljust(110))
            if self.done >= self.total:
                self.stream.write("\n")
        else:
            tenth = int(frac * 10)
            if tenth != self._last_tenth or self.done >= self.total:
                self._last_tenth = tenth
                self.stream.write(line + "\n")
        self.stream.flush()


@dataclass
class Timed:
    """The outcome of one query repeated: the first result and the query times."""

    result: PlanResult
    seconds: list[float]

    @property
    def median(self) -> float:
        """Median query time, seconds."""
        return statistics.median(self.seconds)


def time_method(env: Environment, spec: MethodSpec, start: np.ndarray, goal: np.ndarray,
                repeats: int, time_limit: float | None = None) -> Timed:
    """Plan the same query ``repeats`` times with a prepared planner; keep every query time.

    Parameters
    ----------
    env : Environment
        The environment (its planner for ``spec`` is prepared on first use and reused).
    spec : MethodSpec
        The method and options.
    start, goal : numpy.ndarray
        The query, world coordinates.
    repeats : int
        How many times to plan it.
    time_limit : float, optional
        Per query.

    Returns
    -------
    Timed
    """
    first: PlanResult | None = None
    seconds = []
    for _ in range(max(repeats, 1)):
        res = env.plan(start, goal, spec.method, time_limit=time_limit, **spec.options)
        seconds.append(float(res.stats["seconds"]))
        first = first or res
    assert first is not None
    return Timed(first, seconds)


def path_to_text(path: np.ndarray) -> str:
    """Format a path as ``"x y;x y;..."`` (full precision), for a CSV cell."""
    return ";".join(f"{x!r} {y!r}" for x, y in np.asarray(path, dtype=float).tolist())


def path_from_text(text: str) -> np.ndarray:
    """Parse :func:`path_to_text` output; empty text gives shape (0, 2)."""
    if not text:
        return np.empty((0, 2))
    return np.array([[float(v) for v in pair.split()] for pair in text.split(";")])
