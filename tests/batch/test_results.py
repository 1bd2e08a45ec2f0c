import json
import math

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.batch.results import (
    check_results_path,
    encoder_for,
    open_results,
    read_results,
)
from igpath.batch.rows import BatchRow

from .helpers import pyarrow_or_skip


def _rows(start, n, dim=2):
    out = []
    for i in range(start, start + n):
        if i % 3 == 2:
            out.append(BatchRow(f"r{i}", "invalid", math.inf, math.inf, 0, 1e-4,
                                'start lies inside "obstacle 0", here', np.empty((0, 2))))
        else:
            path = np.array([[0.1 * i, 1 / 3] + [5.0] * (dim - 2), [2.0, 2 ** 0.5]
                             + [7.0] * (dim - 2)])
            out.append(BatchRow(f"r{i}", "success", 1 / 7 + i, 1 / 7 + i, 2, 2e-3, "",
                                path))
    return out


def _same(a, b):
    assert [r.id for r in a] == [r.id for r in b]
    for x, y in zip(a, b, strict=True):
        assert (x.status, x.length, x.cost, x.waypoints, x.seconds, x.message) == \
            (y.status, y.length, y.cost, y.waypoints, y.seconds, y.message)
        np.testing.assert_array_equal(x.path, y.path)  # bit for bit


@pytest.mark.parametrize("suffix", [".csv", ".geojson"])
def test_rows_round_trip_exactly_and_file_is_valid_after_every_chunk(tmp_path, suffix):
    path = tmp_path / f"r{suffix}"
    writer = open_results(path)
    encode = encoder_for(suffix)
    for k in range(3):
        writer.append(encode(_rows(4 * k, 4)))
        _same(read_results(path), _rows(0, 4 * (k + 1)))  # readable while still open
    writer.close()
    if suffix == ".geojson":
        data = json.loads(path.read_text())
        assert data["type"] == "FeatureCollection" and len(data["features"]) == 12
        assert data["features"][2]["geometry"] is None
        assert data["features"][0]["geometry"]["type"] == "LineString"


@pytest.mark.parametrize("suffix", [".csv", ".geojson"])
def test_resume_keeps_rows_and_drops_a_torn_last_line(tmp_path, suffix):
    path = tmp_path / f"r{suffix}"
    writer = open_results(path)
    writer.append(encoder_for(suffix)(_rows(0, 5)))
    writer.close()
    text = path.read_bytes()
    # A hard kill in the middle of the next chunk: half a line, no closing bracket.
    torn = encoder_for(suffix)(_rows(5, 1)).encode()
    body = text[:-4] + b",\n" if suffix == ".geojson" else text
    path.write_bytes(body + torn[: len(torn) // 2])
    writer = open_results(path, resume=True)
    assert writer.done == {f"r{i}" for i in range(5)}
    assert writer.earlier == {"success": 4, "invalid": 1}
    writer.append(encoder_for(suffix)(_rows(5, 3)))
    writer.close()
    _same(read_results(path), _rows(0, 8))


def test_empty_results_files_are_valid(tmp_path):
    for suffix in (".csv", ".geojson"):
        path = tmp_path / f"e{suffix}"
        open_results(path).close()
        assert read_results(path) == []
        assert open_results(path, resume=True).done == set()


def test_three_d_paths_round_trip(tmp_path):
    path = tmp_path / "r.csv"
    writer = open_results(path)
    writer.append(encoder_for(".csv")(_rows(0, 3, dim=3)))
    writer.close()
    _same(read_results(path), _rows(0, 3, dim=3))


def test_resume_refuses_a_foreign_file(tmp_path):
    for suffix, text in ((".csv", "a,b\n1,2\n"), (".geojson", '{"type": "Point"}\n')):
        path = tmp_path / f"f{suffix}"
        path.write_text(text)
        with pytest.raises(InvalidInputError, match="cannot resume"):
            open_results(path, resume=True)
        assert path.read_text() == text  # untouched


def test_check_results_path(tmp_path):
    assert check_results_path(tmp_path / "r.CSV", geo=False) == ".csv"
    with pytest.raises(InvalidInputError, match="unknown results suffix '.json'"):
        check_results_path(tmp_path / "r.json", geo=False)
    with pytest.raises(InvalidInputError, match="need a geographic scenario"):
        check_results_path(tmp_path / "r.geojson", geo=False)
    assert check_results_path(tmp_path / "r.geojson", geo=True) == ".geojson"
    with pytest.raises(InvalidInputError, match="folder does not exist"):
        check_results_path(tmp_path / "no" / "r.csv", geo=False)


def test_parquet_round_trip_and_resume(tmp_path):
    pyarrow_or_skip()
    path = tmp_path / "r.parquet"
    writer = open_results(path)
    writer.append(encoder_for(".parquet")(_rows(0, 4)))
    writer.close()
    _same(read_results(path), _rows(0, 4))
    writer = open_results(path, resume=True)
    assert writer.done == {f"r{i}" for i in range(4)}
    writer.append(encoder_for(".parquet")(_rows(4, 4)))
    writer.close()
    _same(read_results(path), _rows(0, 8))
