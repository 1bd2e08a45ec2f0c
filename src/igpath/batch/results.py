"""Batch results files by suffix (``.csv``, ``.geojson``, ``.parquet``), written as rows finish.

Every format keeps the file valid between chunks, so an interrupted batch leaves the rows it
finished and ``--resume`` can carry on:

- ``.csv`` and ``.geojson`` hold one row per line and get whole chunks appended (a
  GeoJSON FeatureCollection is closed again after each chunk). A line torn by a hard kill
  is dropped when the batch resumes.
- ``.parquet`` is written to a temporary file beside the target and moved over it when the
  batch ends or is interrupted (a Parquet file is readable only once closed); resuming copies
  the rows already there into the new file first.

Rows are encoded in the worker that planned them (:func:`encoder_for`), so the process that
writes the file only writes.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..io.atomic import write_atomic
from .rows import ROW_COLUMNS, BatchRow

__all__ = ["RESULT_FORMATS", "ResultsWriter", "encoder_for", "open_results", "read_results",
           "check_results_path"]


def _num(x: float) -> str:
    return repr(float(x)) if math.isfinite(x) else ""


def _path_text(path: np.ndarray) -> str:
    """``"x y;x y;..."`` (full precision; three numbers a point in 3-D)."""
    return ";".join(" ".join(repr(v) for v in p) for p in np.asarray(path, float).tolist())


def _path_from_text(text: str) -> np.ndarray:
    if not text:
        return np.empty((0, 2))
    return np.array([[float(v) for v in p.split()] for p in text.split(";")])


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


class ResultsWriter:
    """An open results file: ``done`` (ids already in it), ``append(payload)``, ``close()``.

    ``earlier`` counts the statuses of the rows that were already in the file.
    """

    done: set[str]
    earlier: Counter

    def append(self, payload: Any) -> None:  # pragma: no cover - abstract
        """Add one chunk of encoded rows."""
        raise NotImplementedError

    def close(self) -> None:  # pragma: no cover - abstract
        """Finish the file (it is valid after every append too, except Parquet)."""
        raise NotImplementedError


# -- CSV -----------------------------------------------------------------------------------------
_CSV_HEADER = ",".join(ROW_COLUMNS) + "\n"


def encode_csv(rows: Sequence[BatchRow]) -> str:
    """Return rows as CSV lines (no header)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    for r in rows:
        writer.writerow([r.id, r.status, _num(r.length), _num(r.cost), r.waypoints,
                         repr(r.seconds), r.message, _path_text(r.path)])
    return buffer.getvalue()


class CsvWriter(ResultsWriter):
    """Append CSV rows to a file that starts with the header line."""

    def __init__(self, path: Path, resume: bool) -> None:
        self.path = path
        self.done, self.earlier = set(), Counter()
        if resume and path.exists():
            size = self._recover()
        else:
            write_atomic(path, _CSV_HEADER)
            size = len(_CSV_HEADER)
        self._fh = path.open("r+b")
        self._fh.seek(size)
        self._fh.truncate()

    def _recover(self) -> int:
        """Read the ids already written; return the size up to the last complete line."""
        good = 0
        with self.path.open("rb") as fh:
            header = fh.readline()
            if header.decode("utf-8", "replace") != _CSV_HEADER:
                raise InvalidInputError(f"{self.path}: not an igpath batch results file (its "
                                        f"header is not {_CSV_HEADER.strip()!r}); cannot resume")
            good = fh.tell()
            for line in fh:
                if not line.endswith(b"\n"):
                    break  # torn by a hard kill: dropped, planned again
                try:
                    (fields,) = csv.reader([line.decode("utf-8")])
                except (UnicodeDecodeError, ValueError, csv.Error):
                    break
                if len(fields) != len(ROW_COLUMNS):
                    break
                self.done.add(fields[0])
                self.earlier[fields[1]] += 1
                good += len(line)
        return good

    def append(self, payload: str) -> None:
        """Append complete lines and flush them to the file."""
        if payload:
            self._fh.write(payload.encode("utf-8"))
            self._fh.flush()

    def close(self) -> None:
        """Close the file."""
        self._fh.close()


def _read_csv(path: Path) -> Iterator[BatchRow]:
    with path.open(encoding="utf-8", newline="") as fh:
        for rec in csv.DictReader(fh):
            def num(key: str, rec: dict = rec) -> float:
                return float(rec[key]) if rec[key] else math.inf
            yield BatchRow(rec["id"], rec["status"], num("length"), num("cost"),
                           int(rec["waypoints"]), float(rec["seconds"]), rec["message"],
                           _path_from_text(rec["path"]))


# -- GeoJSON -------------------------------------------------------------------------------------
_GEOJSON_HEAD = '{"type": "FeatureCollection", "features": [\n'
_GEOJSON_TAIL = "\n]}\n"


def _feature(r: BatchRow) -> dict[str, Any]:
    geometry = {"type": "LineString", "coordinates": r.path.tolist()} if len(r.path) else None
    return {"type": "Feature", "geometry": geometry,
            "properties": {"id": r.id, "status": r.status, "length": _finite_or_none(r.length),
                           "cost": _finite_or_none(r.cost), "waypoints": r.waypoints,
                           "seconds": r.seconds, "message": r.message}}


def encode_geojson(rows: Sequence[BatchRow]) -> str:
    """Return rows as GeoJSON Features, one per line, joined by commas."""
    return ",\n".join(json.dumps(_feature(r), allow_nan=False) for r in rows)


class GeoJsonWriter(ResultsWriter):
    """A FeatureCollection with one Feature per line, closed again after every chunk."""

    def __init__(self, path: Path, resume: bool) -> None:
        self.path = path
        self.done, self.earlier = set(), Counter()
        if resume and path.exists():
            end, count = self._recover()
        else:
            write_atomic(path, _GEOJSON_HEAD + _GEOJSON_TAIL.lstrip("\n"))
            end, count = len(_GEOJSON_HEAD), 0
        self._fh = path.open("r+b")
        self._end, self._count = end, count
        self._write_tail()

    def _recover(self) -> tuple[int, int]:
        with self.path.open("rb") as fh:
            if fh.readline().decode("utf-8", "replace") != _GEOJSON_HEAD:
                raise InvalidInputError(f"{self.path}: not an igpath batch results file "
                                        "(written by 'igpath batch'); cannot resume")
            offset = end = len(_GEOJSON_HEAD.encode())
            count = 0
            for line in fh:
                try:
                    feature = json.loads(line.decode("utf-8").rstrip().rstrip(","))
                    qid = feature["properties"]["id"]
                except (UnicodeDecodeError, ValueError, KeyError, TypeError):
                    break  # the closing "]}" or a torn line
                self.done.add(str(qid))
                self.earlier[str(feature["properties"].get("status"))] += 1
                count += 1
                end = offset + len(line.rstrip(b",\n"))  # just after the feature's "}"
                offset += len(line)
        return end, count

    def _write_tail(self) -> None:
        self._fh.seek(self._end)
        self._fh.write(_GEOJSON_TAIL.encode() if self._count else b"]}\n")
        self._fh.truncate()
        self._fh.flush()

    def append(self, payload: str) -> None:
        """Add features and close the collection again, in one write."""
        if not payload:
            return
        data = ((",\n" if self._count else "") + payload).encode("utf-8")
        self._fh.seek(self._end)
        self._fh.write(data + _GEOJSON_TAIL.encode())
        self._fh.flush()
        self._end += len(data)
        self._count += payload.count("\n") + 1

    def close(self) -> None:
        """Close the file."""
        self._fh.close()


def _read_geojson(path: Path) -> Iterator[BatchRow]:
    data = json.loads(path.read_text(encoding="utf-8"))
    for f in data["features"]:
        p = f["properties"]
        coords = f["geometry"]["coordinates"] if f["geometry"] else []
        yield BatchRow(str(p["id"]), p["status"],
                       math.inf if p["length"] is None else float(p["length"]),
                       math.inf if p["cost"] is None else float(p["cost"]), int(p["waypoints"]),
                       float(p["seconds"]), p["message"],
                       np.array(coords, dtype=float).reshape(-1, 2 if not coords
                                                             else len(coords[0])))


# -- Parquet -------------------------------------------------------------------------------------
def encode_parquet(rows: Sequence[BatchRow]) -> dict[str, list]:
    """Return rows as columns (lists) for a Parquet row group."""
    return {
        "id": [r.id for r in rows],
        "status": [r.status for r in rows],
        "length": [_finite_or_none(r.length) for r in rows],
        "cost": [_finite_or_none(r.cost) for r in rows],
        "waypoints": [r.waypoints for r in rows],
        "seconds": [r.seconds for r in rows],
        "message": [r.message for r in rows],
        "path": [r.path.tolist() for r in rows],
    }


class ParquetWriter(ResultsWriter):
    """Row groups written to a temporary file, moved over the target on close."""

    ROW_GROUP = 8192

    def __init__(self, path: Path, resume: bool) -> None:
        from .queries import _pyarrow_parquet

        pq = _pyarrow_parquet(str(path))
        import pyarrow as pa

        self._pa, self.path, self.done, self.earlier = pa, path, set(), Counter()
        self._schema = pa.schema([
            ("id", pa.string()), ("status", pa.string()), ("length", pa.float64()),
            ("cost", pa.float64()), ("waypoints", pa.int64()), ("seconds", pa.float64()),
            ("message", pa.string()), ("path", pa.list_(pa.list_(pa.float64())))])
        self._tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
        self._writer = pq.ParquetWriter(self._tmp, self._schema)
        self._buffer: dict[str, list] = {name: [] for name in self._schema.names}
        if resume and path.exists():
            try:
                old = pq.ParquetFile(path)
                if old.schema_arrow.names != self._schema.names:
                    raise ValueError("other columns")
                for i in range(old.num_row_groups):
                    group = old.read_row_group(i).cast(self._schema)
                    self.done.update(group.column("id").to_pylist())
                    self.earlier.update(group.column("status").to_pylist())
                    self._writer.write_table(group)
            except Exception as exc:  # a foreign or damaged file: say so, do not overwrite it
                self._writer.close()
                self._tmp.unlink(missing_ok=True)
                raise InvalidInputError(f"{path}: cannot resume from it ({exc})") from None

    def append(self, payload: dict[str, list]) -> None:
        """Buffer a chunk; write a row group when enough rows are waiting."""
        for name, values in payload.items():
            self._buffer[name].extend(values)
        if len(self._buffer["id"]) >= self.ROW_GROUP:
            self._flush()

    def _flush(self) -> None:
        if self._buffer["id"]:
            self._writer.write_table(self._pa.table(self._buffer, schema=self._schema))
            self._buffer = {name: [] for name in self._schema.names}

    def close(self) -> None:
        """Write what is buffered, close, and move the file into place."""
        try:
            self._flush()
        finally:
            self._writer.close()
        os.replace(self._tmp, self.path)


def _read_parquet(path: Path) -> Iterator[BatchRow]:
    from .queries import _pyarrow_parquet

    table = _pyarrow_parquet(str(path)).read_table(path).to_pylist()
    for r in table:
        path_ = np.array(r["path"], dtype=float)
        yield BatchRow(r["id"], r["status"],
                       math.inf if r["length"] is None else r["length"],
                       math.inf if r["cost"] is None else r["cost"], r["waypoints"],
                       r["seconds"], r["message"], path_.reshape(-1, 2) if not len(path_)
                       else path_)


# -- the registry ---------------------------------------------------------------------------------
#: suffix → (row encoder, writer class, reader, needs a geographic scenario)
RESULT_FORMATS: dict[str, tuple[Callable[[Sequence[BatchRow]], Any], type[ResultsWriter],
                                Callable[[Path], Iterator[BatchRow]], bool]] = {
    ".csv": (encode_csv, CsvWriter, _read_csv, False),
    ".geojson": (encode_geojson, GeoJsonWriter, _read_geojson, True),
    ".parquet": (encode_parquet, ParquetWriter, _read_parquet, False),
}


def check_results_path(path: str | os.PathLike[str], geo: bool) -> str:
    """Return the results file's suffix, or raise if it cannot be written.

    Parameters
    ----------
    path : path-like
        The results file.
    geo : bool
        Whether the scenario is geographic.

    Returns
    -------
    str
        The suffix, lower case.

    Raises
    ------
    InvalidInputError
        On an unknown suffix, ``.geojson`` for a planar scenario, or a missing folder.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in RESULT_FORMATS:
        raise InvalidInputError(f"{path}: unknown results suffix {suffix!r}; choose one of "
                                f"{', '.join(sorted(RESULT_FORMATS))}")
    if RESULT_FORMATS[suffix][3] and not geo:
        raise InvalidInputError(f"{path}: {suffix} results need a geographic scenario "
                                "(a .geojson input)")
    if not Path(path).resolve().parent.is_dir():
        raise InvalidInputError(f"{path}: the folder does not exist")
    return suffix


def encoder_for(suffix: str) -> Callable[[Sequence[BatchRow]], Any]:
    """Return the function that encodes rows for a results file ending in ``suffix``."""
    return RESULT_FORMATS[suffix][0]


def open_results(path: str | os.PathLike[str], resume: bool = False) -> ResultsWriter:
    """Open a results file for writing (or, with ``resume``, for adding to).

    Parameters
    ----------
    path : path-like
        The file; its suffix picks the format.
    resume : bool
        Keep the rows already in the file (their ids are in ``writer.done``) and add to them.

    Returns
    -------
    ResultsWriter
    """
    suffix = Path(path).suffix.lower()
    return RESULT_FORMATS[suffix][1](Path(path), resume)


def read_results(path: str | os.PathLike[str]) -> list[BatchRow]:
    """Read a results file back as rows (for tests and small batches).

    Parameters
    ----------
    path : path-like
        A file written by ``igpath batch``.

    Returns
    -------
    list of BatchRow
    """
    suffix = Path(path).suffix.lower()
    if suffix not in RESULT_FORMATS:
        raise InvalidInputError(f"{path}: unknown results suffix {suffix!r}")
    return list(RESULT_FORMATS[suffix][2](Path(path)))
