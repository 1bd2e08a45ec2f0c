"""Batch queries: a table of ``id, start, goal`` read from CSV or Parquet, validated once.

A query file is checked from end to end before anything is planned (every id, every number,
every column), so a typo on row 900,000 is an :class:`~igpath.InvalidInputError` naming that
row and column, not a half-written result file. It is then read a second time, in chunks, as
the batch runs: the queries are never all held in memory.

Columns (a header row is required; other columns are ignored):

- planar scenarios: ``id, start_x, start_y, goal_x, goal_y``
- geographic scenarios (``.geojson``): ``id, start_lon, start_lat, goal_lon, goal_lat``
- optionally, both ``start_z`` and ``goal_z`` (altitudes) for 3-D queries.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..geometry.coercion import MAX_COORDINATE

__all__ = ["Query", "QueryChunk", "QueryTable", "QueryFile", "QueryList", "as_query_table",
           "query_columns", "read_queries"]

_Z_COLUMNS = ("start_z", "goal_z")


def query_columns(geo: bool) -> tuple[str, ...]:
    """Return the coordinate columns a query file needs, in order (without ``id``).

    Parameters
    ----------
    geo : bool
        True for a geographic scenario (lon/lat columns).

    Returns
    -------
    tuple of str
    """
    a, b = ("lon", "lat") if geo else ("x", "y")
    return (f"start_{a}", f"start_{b}", f"goal_{a}", f"goal_{b}")


@dataclass(frozen=True)
class Query:
    """One query: an id, a start and a goal ((x, y), (lon, lat), or with a third z value)."""

    id: str
    start: tuple[float, ...]
    goal: tuple[float, ...]


@dataclass(frozen=True)
class QueryChunk:
    """A few queries in the compact form sent to workers: ids and one float64 array.

    ``coords`` has shape (n, 2 * dim): the start's coordinates, then the goal's.
    """

    ids: list[str]
    coords: np.ndarray

    @property
    def dim(self) -> int:
        """2, or 3 with altitudes."""
        return self.coords.shape[1] // 2

    def __len__(self) -> int:
        return len(self.ids)

    def queries(self) -> Iterator[Query]:
        """Yield the chunk's queries one by one."""
        d = self.dim
        for qid, row in zip(self.ids, self.coords.tolist(), strict=True):
            yield Query(qid, tuple(row[:d]), tuple(row[d:]))


class QueryTable:
    """Validated queries that can be read (again) in chunks.

    Attributes
    ----------
    count : int
        Number of queries.
    dim : int
        2, or 3 when the table has ``start_z`` and ``goal_z``.
    geo : bool
        Whether the coordinates are lon/lat.
    bounds : tuple of float
        ``(min x, min y, max x, max y)`` over every start and goal (lon/lat when ``geo``).
    altitudes : tuple of float
        ``(min z, max z)`` over every start and goal; ``(0.0, 0.0)`` for 2-D queries.
    """

    count: int
    dim: int
    geo: bool
    bounds: tuple[float, float, float, float]
    altitudes: tuple[float, float]

    def chunks(self, size: int, skip: set[str] | frozenset[str] = frozenset()
               ) -> Iterator[QueryChunk]:  # pragma: no cover - abstract
        """Yield the queries whose id is not in ``skip``, ``size`` at a time."""
        raise NotImplementedError


def _number(text: Any, where: str, column: str) -> float:
    if isinstance(text, bool):
        raise InvalidInputError(f"{where}, column {column}: expected a number, got {text!r}")
    if isinstance(text, str):
        text = text.strip()
        if not text:
            raise InvalidInputError(f"{where}, column {column}: empty")
    try:
        value = float(text)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(
            f"{where}, column {column}: expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise InvalidInputError(f"{where}, column {column}: must be finite, got {text!r}")
    if abs(value) > MAX_COORDINATE:
        raise InvalidInputError(
            f"{where}, column {column}: must be within ±{MAX_COORDINATE:g}, got {text!r}")
    return value


def _check_lonlat(values: Sequence[float], columns: Sequence[str], where: str) -> None:
    for value, column in zip(values, columns, strict=False):
        limit = 180.0 if column.endswith("_lon") else 90.0 if column.endswith("_lat") else None
        if limit is not None and not (-limit <= value <= limit):
            raise InvalidInputError(
                f"{where}, column {column}: must be within ±{limit:g} degrees, got {value!r}")


def _as_id(value: Any, where: str) -> str:
    if value is None or isinstance(value, bool | float):
        raise InvalidInputError(f"{where}, column id: expected a text or whole-number id, "
                                f"got {value!r}")
    text = str(value).strip()
    if not text:
        raise InvalidInputError(f"{where}, column id: empty")
    if any(c in text for c in "\r\n"):
        raise InvalidInputError(f"{where}, column id: must be one line, got {text!r}")
    return text


class _Columns:
    """Which columns a header holds, checked against the scenario kind."""

    def __init__(self, header: Sequence[str], geo: bool, what: str) -> None:
        names = [h.strip() for h in header]
        wanted = ("id",) + query_columns(geo)
        missing = [c for c in wanted if c not in names]
        if missing:
            hint = ""
            other = query_columns(not geo)
            if any(c in names for c in other):
                hint = (" (lon/lat columns are for .geojson scenarios)" if not geo
                        else " (this is a geographic scenario: give lon/lat columns)")
            raise InvalidInputError(f"{what}: missing column(s) {', '.join(missing)}; "
                                    f"a query file needs {', '.join(wanted)}{hint}")
        seen = {c for c in names if names.count(c) > 1 and c in wanted + _Z_COLUMNS}
        if seen:
            raise InvalidInputError(f"{what}: column(s) {', '.join(sorted(seen))} appear twice")
        has_z = [c in names for c in _Z_COLUMNS]
        if any(has_z) and not all(has_z):
            raise InvalidInputError(f"{what}: give both start_z and goal_z, or neither")
        self.dim = 3 if all(has_z) else 2
        a0, a1, b0, b1 = query_columns(geo)
        order = (a0, a1, "start_z", b0, b1, "goal_z") if self.dim == 3 else (a0, a1, b0, b1)
        self.coordinate_names = order
        self.index = [names.index(c) for c in order]
        self.id_index = names.index("id")
        self.width = len(names)


class QueryFile(QueryTable):
    """A CSV or Parquet query file, validated on construction and streamed in chunks.

    Parameters
    ----------
    path : path-like
        ``.csv`` or ``.parquet`` (Parquet needs pyarrow).
    geo : bool
        True for a geographic scenario (lon/lat columns).

    Raises
    ------
    InvalidInputError
        On a missing file, an unknown suffix, a missing column, a bad value, a duplicate id
        or no queries; the message names the row and column.
    """

    def __init__(self, path: str | os.PathLike[str], geo: bool = False) -> None:
        self.path = Path(path)
        self.geo = geo
        self.suffix = self.path.suffix.lower()
        if self.suffix not in (".csv", ".parquet"):
            raise InvalidInputError(f"{path}: unknown query file suffix {self.suffix!r}; "
                                    "choose .csv or .parquet")
        if not self.path.is_file():
            raise InvalidInputError(f"{path}: no such file")
        ids: set[str] = set()
        count = 0
        boxes = []
        for chunk in self._read(4096):
            for n, qid in enumerate(chunk.ids):
                if qid in ids:
                    raise InvalidInputError(
                        f"{path}: row {count + n + 1}, column id: {qid!r} appears twice")
                ids.add(qid)
            count += len(chunk)
            boxes.append(_box(chunk))
        if count == 0:
            raise InvalidInputError(f"{path}: no queries (only a header, or empty)")
        self.count = count
        self.bounds, self.altitudes = _box_of(np.array(boxes))

    def chunks(self, size: int, skip: set[str] | frozenset[str] = frozenset()
               ) -> Iterator[QueryChunk]:
        """Yield the queries whose id is not in ``skip``, at most ``size`` at a time."""
        yield from _rechunk(self._read(max(size, 1)), size, skip)

    def _read(self, size: int) -> Iterator[QueryChunk]:
        if self.suffix == ".csv":
            yield from self._read_csv(size)
        else:
            yield from self._read_parquet(size)

    def _read_csv(self, size: int) -> Iterator[QueryChunk]:
        what = str(self.path)
        try:
            fh = self.path.open(encoding="utf-8-sig", newline="")
        except OSError as exc:
            raise InvalidInputError(f"{what}: cannot be read ({exc})") from None
        with fh:
            reader = csv.reader(fh)
            try:
                header = next(reader, None)
                if header is None:
                    raise InvalidInputError(f"{what}: empty (a header row is needed)")
                cols = _Columns(header, self.geo, what)
                self.dim = cols.dim
                ids: list[str] = []
                values: list[list[float]] = []
                for row_number, row in enumerate(reader, start=1):
                    if not row or all(not c.strip() for c in row):
                        continue  # a blank line
                    where = f"{what}: row {row_number} (line {reader.line_num})"
                    if len(row) != cols.width:
                        raise InvalidInputError(
                            f"{where}: expected {cols.width} fields, got {len(row)}")
                    ids.append(_as_id(row[cols.id_index], where))
                    coords = [_number(row[i], where, c)
                              for i, c in zip(cols.index, cols.coordinate_names, strict=True)]
                    if self.geo:
                        _check_lonlat(coords, cols.coordinate_names, where)
                    values.append(coords)
                    if len(ids) >= size:
                        yield QueryChunk(ids, np.array(values, dtype=np.float64))
                        ids, values = [], []
            except (UnicodeDecodeError, csv.Error) as exc:
                raise InvalidInputError(f"{what}: not a readable CSV file ({exc})") from None
            if ids:
                yield QueryChunk(ids, np.array(values, dtype=np.float64))

    def _read_parquet(self, size: int) -> Iterator[QueryChunk]:
        what = str(self.path)
        pq = _pyarrow_parquet(what)
        try:
            pf = pq.ParquetFile(self.path)
        except Exception as exc:  # pyarrow raises its own error types for a bad file
            raise InvalidInputError(f"{what}: not a readable Parquet file ({exc})") from None
        cols = _Columns(pf.schema_arrow.names, self.geo, what)
        self.dim = cols.dim
        names = ["id", *cols.coordinate_names]
        first = 0
        for batch in pf.iter_batches(batch_size=size, columns=names):
            data = batch.to_pydict()
            ids = []
            values = []
            for n in range(batch.num_rows):
                where = f"{what}: row {first + n + 1}"
                ids.append(_as_id(data["id"][n], where))
                coords = [_number(data[c][n], where, c) for c in cols.coordinate_names]
                if self.geo:
                    _check_lonlat(coords, cols.coordinate_names, where)
                values.append(coords)
            first += batch.num_rows
            if ids:
                yield QueryChunk(ids, np.array(values, dtype=np.float64))


def _box(chunk: QueryChunk) -> list[float]:
    """Return ``[min x, min y, min z, max x, max y, max z]`` over a chunk's ends (z 0 in 2-D)."""
    d = chunk.dim
    points = np.vstack([chunk.coords[:, :d], chunk.coords[:, d:]])
    if d == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    return [*points.min(axis=0).tolist(), *points.max(axis=0).tolist()]


def _box_of(boxes: np.ndarray) -> tuple[tuple[float, float, float, float], tuple[float, float]]:
    """Return the (x, y) box and the z range holding every box of ``boxes`` (:func:`_box`)."""
    lo, hi = boxes[:, :3].min(axis=0).tolist(), boxes[:, 3:].max(axis=0).tolist()
    return (lo[0], lo[1], hi[0], hi[1]), (lo[2], hi[2])


def _pyarrow_parquet(what: str) -> Any:
    """Import pyarrow.parquet, or say plainly that Parquet needs it."""
    try:
        import pyarrow.parquet as pq
    except ImportError as exc:
        raise InvalidInputError(f"{what}: Parquet needs pyarrow (pip install pyarrow); it "
                                f"cannot be imported here: {exc}") from None
    return pq


def _rechunk(chunks: Iterable[QueryChunk], size: int, skip: set[str] | frozenset[str]
             ) -> Iterator[QueryChunk]:
    """Drop the ids in ``skip`` and regroup into chunks of ``size``."""
    ids: list[str] = []
    rows: list[np.ndarray] = []
    for chunk in chunks:
        keep = [i for i, q in enumerate(chunk.ids) if q not in skip] if skip else \
            range(len(chunk.ids))
        for i in keep:
            ids.append(chunk.ids[i])
            rows.append(chunk.coords[i])
            if len(ids) >= size:
                yield QueryChunk(ids, np.array(rows))
                ids, rows = [], []
    if ids:
        yield QueryChunk(ids, np.array(rows))


class QueryList(QueryTable):
    """Queries given in Python: :class:`Query` objects or ``(id, start, goal)`` tuples.

    Parameters
    ----------
    queries : iterable
        Each a :class:`Query`, an ``(id, start, goal)`` tuple, or a mapping with the file
        columns (``id``, ``start_x``, ...).
    geo : bool
        True if the coordinates are lon/lat.

    Raises
    ------
    InvalidInputError
        Naming the query (by position) at fault.
    """

    def __init__(self, queries: Iterable[Any], geo: bool = False) -> None:
        self.geo = geo
        ids: list[str] = []
        rows: list[list[float]] = []
        seen: set[str] = set()
        dim = None
        for n, item in enumerate(queries):
            where = f"query {n}"
            qid, start, goal = self._unpack(item, where)
            qid = _as_id(qid, where)
            if qid in seen:
                raise InvalidInputError(f"{where}, column id: {qid!r} appears twice")
            seen.add(qid)
            start, goal = list(start), list(goal)
            if len(start) != len(goal) or len(start) not in (2, 3):
                raise InvalidInputError(f"{where}: start and goal must both be 2-D or both 3-D "
                                        f"points, got {len(start)} and {len(goal)} values")
            if dim is not None and len(start) != dim:
                raise InvalidInputError(f"{where}: {len(start)}-D, but earlier queries are "
                                        f"{dim}-D")
            dim = len(start)
            names = self._names(dim)
            coords = [_number(v, where, c) for v, c in zip(start + goal, names, strict=True)]
            if geo:
                _check_lonlat(coords, names, where)
            ids.append(qid)
            rows.append(coords)
        if not ids:
            raise InvalidInputError("queries: none given")
        self.dim = dim or 2
        self.count = len(ids)
        self._chunk = QueryChunk(ids, np.array(rows, dtype=np.float64))
        self.bounds, self.altitudes = _box_of(np.array([_box(self._chunk)]))

    def _names(self, dim: int) -> tuple[str, ...]:
        a0, a1, b0, b1 = query_columns(self.geo)
        return (a0, a1, "start_z", b0, b1, "goal_z") if dim == 3 else (a0, a1, b0, b1)

    def _unpack(self, item: Any, where: str) -> tuple[Any, Sequence[Any], Sequence[Any]]:
        if isinstance(item, Query):
            return item.id, item.start, item.goal
        if isinstance(item, dict):
            cols = _Columns(list(item), self.geo, where)
            values = [item[c] for c in cols.coordinate_names]
            d = cols.dim
            return item["id"], values[:d], values[d:]
        try:
            qid, start, goal = item
            start, goal = np.asarray(start, dtype=object).ravel(), \
                np.asarray(goal, dtype=object).ravel()
        except (TypeError, ValueError):
            raise InvalidInputError(f"{where}: expected a Query or (id, start, goal), got "
                                    f"{item!r}") from None
        return qid, start.tolist(), goal.tolist()

    def chunks(self, size: int, skip: set[str] | frozenset[str] = frozenset()
               ) -> Iterator[QueryChunk]:
        """Yield the queries whose id is not in ``skip``, at most ``size`` at a time."""
        yield from _rechunk([self._chunk], max(size, 1), skip)


def read_queries(path: str | os.PathLike[str], geo: bool = False) -> QueryFile:
    """Open and validate a query file (see :class:`QueryFile`).

    Parameters
    ----------
    path : path-like
        ``.csv`` or ``.parquet``.
    geo : bool
        True for lon/lat columns.

    Returns
    -------
    QueryFile
    """
    return QueryFile(path, geo)


def as_query_table(queries: Any, geo: bool = False) -> QueryTable:
    """Return ``queries`` as a :class:`QueryTable`: a path is read, an iterable is listed.

    Parameters
    ----------
    queries : QueryTable, path-like, or iterable
        A table, a query file, or queries in Python (see :class:`QueryList`).
    geo : bool
        True for lon/lat coordinates.

    Returns
    -------
    QueryTable
    """
    if isinstance(queries, QueryTable):
        if queries.geo != geo:
            kind = "lon/lat" if queries.geo else "x/y"
            raise InvalidInputError(f"queries: {kind} coordinates do not fit this scenario")
        return queries
    if isinstance(queries, str | os.PathLike):
        return QueryFile(queries, geo)
    return QueryList(queries, geo)
