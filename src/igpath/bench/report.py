"""Bars and reports: what every ``igpath bench`` subcommand writes and how it judges itself.

A benchmark measures, then states its bars (:class:`Bar`: a measured value against a limit)
and hands both to :func:`write_report`, which writes the raw results as JSON under the shared
provenance record (:func:`igpath.bench.records.provenance`) and a short Markdown summary, and
returns the exit status: 0 when every bar is met, 1 when one is missed. Limits can be changed
from the command line (``--bar KEY=VALUE``), for a stricter run or to prove that a missed bar
really fails (:func:`bar_limits`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from ..io.atomic import write_atomic

__all__ = ["Bar", "bar_limits", "write_report", "read_report", "bars_markdown"]


@dataclass(frozen=True)
class Bar:
    """One promise of a benchmark: ``value`` must be at most (or at least) ``limit``.

    Parameters
    ----------
    key : str
        The name ``--bar KEY=VALUE`` changes the limit by, e.g. ``igp_median_ms``.
    what : str
        What is measured, for the summary ("igp median query time on dense-40").
    value : float
        The measured value (``nan`` when it could not be measured: the bar is missed).
    limit : float
        The limit.
    at_most : bool
        True: met when ``value <= limit``; False: met when ``value >= limit``.
    unit : str
        Printed after the numbers.
    """

    key: str
    what: str
    value: float
    limit: float
    at_most: bool = True
    unit: str = ""

    @property
    def met(self) -> bool:
        """Whether the measured value keeps the limit (a value not measured does not)."""
        if math.isnan(self.value):
            return False
        return self.value <= self.limit if self.at_most else self.value >= self.limit

    def line(self) -> str:
        """One Markdown list item: what, value, limit and the verdict."""
        op = "≤" if self.at_most else "≥"
        unit = f" {self.unit}" if self.unit else ""
        return (f"- {self.what}: {self.value:.4g}{unit} (bar {op} {self.limit:g}{unit}, "
                f"`{self.key}`): {'met' if self.met else '**MISSED**'}")

    def as_dict(self) -> dict[str, Any]:
        """Return the bar as plain data, for the JSON record."""
        return {"key": self.key, "what": self.what, "value": _json_number(self.value),
                "limit": self.limit, "at_most": self.at_most, "unit": self.unit,
                "met": self.met}


def bar_limits(defaults: Mapping[str, float], overrides: Sequence[str] | None) -> dict[str, float]:
    """Merge ``KEY=VALUE`` overrides into a benchmark's default limits.

    Parameters
    ----------
    defaults : mapping
        The benchmark's bar keys and their default limits.
    overrides : sequence of str, optional
        ``"KEY=VALUE"`` items, e.g. from ``--bar``.

    Returns
    -------
    dict
        Every key with its limit.

    Raises
    ------
    InvalidInputError
        If an item is not ``KEY=VALUE``, names no bar of this benchmark, or its value is not
        a finite number.

    Examples
    --------
    >>> bar_limits({"median_ms": 1.0}, ["median_ms=0.5"])
    {'median_ms': 0.5}
    """
    limits = dict(defaults)
    for item in overrides or ():
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or key not in limits:
            raise InvalidInputError(
                f"--bar {item!r}: expected KEY=VALUE with KEY one of {', '.join(sorted(limits))}")
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise InvalidInputError(f"--bar {item!r}: {text!r} is not a finite number")
        limits[key] = value
    return limits


def _json_number(value: Any) -> Any:
    """JSON has no NaN or infinity: such floats become None (``null``)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _clean(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        return _clean(value.tolist())
    return _json_number(value)


def bars_markdown(bars: Sequence[Bar]) -> str:
    """Format the bars as a Markdown list, with the overall verdict first."""
    missed = [b for b in bars if not b.met]
    verdict = ("**Every bar met.**" if not missed
               else f"**{len(missed)} of {len(bars)} bars missed.**")
    return "\n".join([verdict, "", *(b.line() for b in bars)])


def write_report(folder: str | Path, name: str, header: Mapping[str, str], results: Any,
                 bars: Sequence[Bar], title: str, body: str) -> int:
    """Write ``<name>.json`` and ``summary-<name>.md`` into ``folder``; return the exit status.

    Parameters
    ----------
    folder : path-like
        The run's output folder (exists).
    name : str
        The benchmark's name (file stem).
    header : mapping
        The provenance record (:func:`igpath.bench.records.provenance`).
    results : object
        The raw results (dicts, lists, numbers, strings; NaN and infinity become ``null``).
    bars : sequence of Bar
        The bars, judged.
    title : str
        The summary's heading.
    body : str
        Markdown tables and notes, between the provenance line and the bars.

    Returns
    -------
    int
        0 when every bar is met, else 1.
    """
    folder = Path(folder)
    record = {"provenance": dict(header), "bars": [b.as_dict() for b in bars],
              "results": _clean(results)}
    write_atomic(folder / f"{name}.json", json.dumps(record, indent=1, allow_nan=False) + "\n")
    prov = ", ".join(f"{k} {header[k]}" for k in ("igpath", "revision", "numpy", "shapely",
                                                   "python", "cpus", "load_average",
                                                   "date_utc") if k in header)
    summary = "\n".join([f"# {title}", "", f"`{header.get('command', '')}` — {prov}.", "",
                         body.strip(), "", "## Bars", "", bars_markdown(bars), ""])
    write_atomic(folder / f"summary-{name}.md", summary)
    return 0 if all(b.met for b in bars) else 1


def read_report(path: str | Path) -> dict[str, Any]:
    """Read a JSON record written by :func:`write_report`.

    Raises
    ------
    InvalidInputError
        If the file is missing or is not such a record.
    """
    path = Path(path)
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such file (run the benchmark first)") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidInputError(f"{path}: not a benchmark record ({exc})") from None
    if not isinstance(record, dict) or not {"provenance", "bars", "results"} <= record.keys():
        raise InvalidInputError(f"{path}: not a benchmark record (no provenance/bars/results)")
    return record
