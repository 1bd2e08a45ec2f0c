import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.batch.queries import Query, QueryFile, QueryList, as_query_table, query_columns

from .helpers import pyarrow_or_skip


def _csv(tmp_path, text, name="q.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_reads_planar_csv_in_chunks_and_ignores_extra_columns(tmp_path):
    rows = "\n".join(f"q{i},{i},0.5,{i + 1},2,extra" for i in range(10))
    path = _csv(tmp_path, "id,start_x,start_y,goal_x,goal_y,note\n" + rows + "\n")
    table = QueryFile(path)
    assert table.count == 10 and table.dim == 2 and not table.geo
    chunks = list(table.chunks(4))
    assert [len(c) for c in chunks] == [4, 4, 2]
    first = next(chunks[0].queries())
    assert first == Query("q0", (0.0, 0.5), (1.0, 2.0))
    np.testing.assert_array_equal(chunks[2].coords, [[8, 0.5, 9, 2], [9, 0.5, 10, 2]])


def test_skip_drops_done_ids_and_regroups(tmp_path):
    rows = "\n".join(f"{i},0,0,1,1" for i in range(10))
    table = QueryFile(_csv(tmp_path, "id,start_x,start_y,goal_x,goal_y\n" + rows))
    left = [q for c in table.chunks(3, skip={"0", "4", "5", "9"}) for q in c.ids]
    assert left == ["1", "2", "3", "6", "7", "8"]


def test_geographic_columns_and_altitudes(tmp_path):
    path = _csv(tmp_path, "goal_lat,id,start_lon,start_lat,goal_lon,start_z,goal_z\n"
                          "51.1,a,7.0,51.0,7.1,30,60\n")
    table = QueryFile(path, geo=True)
    assert table.dim == 3
    (chunk,) = table.chunks(10)
    assert next(chunk.queries()) == Query("a", (7.0, 51.0, 30.0), (7.1, 51.1, 60.0))
    assert query_columns(True) == ("start_lon", "start_lat", "goal_lon", "goal_lat")


@pytest.mark.parametrize("text, match", [
    ("id,start_x,start_y,goal_x\nq,1,2,3\n", "missing column.*goal_y"),
    ("id,start_lon,start_lat,goal_lon,goal_lat\nq,1,2,3,4\n", "lon/lat columns are for .geojson"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,abc,3,4\n", "row 1 \\(line 2\\), column start_y: "
                                                         "expected a number, got 'abc'"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,4\nr,1,2,,4\n", "row 2 .*column goal_x: empty"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,nan\n", "goal_y: must be finite"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,1e400\n", "goal_y: must be finite"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,1e13\n", "goal_y: must be within"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,4\nq,5,6,7,8\n", "row 2, column id: 'q' "
                                                                   "appears twice"),
    ("id,start_x,start_y,goal_x,goal_y\n ,1,2,3,4\n", "row 1 .*column id: empty"),
    ("id,start_x,start_y,goal_x,goal_y\nq,1,2,3,4,5\n", "row 1 .*expected 5 fields, got 6"),
    ("id,start_x,start_y,goal_x,goal_y\n", "no queries"),
    ("", "empty"),
    ("id,start_x,start_y,goal_x,goal_y,start_z\nq,1,2,3,4,5\n", "both start_z and goal_z"),
    ("id,start_x,start_y,goal_x,goal_y,id\nq,1,2,3,4,q\n", "id appear twice"),
])
def test_bad_query_files_name_row_and_column(tmp_path, text, match):
    with pytest.raises(InvalidInputError, match=match):
        QueryFile(_csv(tmp_path, text))


def test_bad_lonlat_range_and_geo_hint(tmp_path):
    path = _csv(tmp_path, "id,start_lon,start_lat,goal_lon,goal_lat\nq,7,95,7,51\n")
    with pytest.raises(InvalidInputError, match="row 1 .*start_lat: must be within ±90"):
        QueryFile(path, geo=True)
    planar = _csv(tmp_path, "id,start_x,start_y,goal_x,goal_y\nq,1,2,3,4\n", "p.csv")
    with pytest.raises(InvalidInputError, match="geographic scenario: give lon/lat"):
        QueryFile(planar, geo=True)


def test_missing_file_unknown_suffix_and_non_utf8(tmp_path):
    with pytest.raises(InvalidInputError, match="no such file"):
        QueryFile(tmp_path / "none.csv")
    with pytest.raises(InvalidInputError, match="choose .csv or .parquet"):
        QueryFile(_csv(tmp_path, "x", "q.txt"))
    bad = tmp_path / "b.csv"
    bad.write_bytes(b"id,start_x,start_y,goal_x,goal_y\n\xff\xfe,1,2,3,4\n")
    with pytest.raises(InvalidInputError, match="not a readable CSV"):
        QueryFile(bad)


def test_query_list_accepts_queries_tuples_and_mappings():
    table = QueryList([Query("a", (0, 0), (1, 1)), ("b", [2, 2], np.array([3, 3])),
                       {"id": 7, "start_x": 4, "start_y": 4, "goal_x": 5, "goal_y": 5}])
    ids = [q.id for c in table.chunks(2) for q in c.queries()]
    assert ids == ["a", "b", "7"] and table.count == 3


@pytest.mark.parametrize("queries, match", [
    ([("a", (0, 0), (1, 1)), ("a", (0, 0), (1, 1))], "query 1, column id: 'a' appears twice"),
    ([("a", (0, 0), (1, 1, 2))], "query 0: start and goal must both be 2-D or both 3-D"),
    ([("a", (0, 0), (1, "x"))], "query 0, column goal_y: expected a number"),
    ([("a", (0, 0), (1, True))], "query 0, column goal_y: expected a number"),
    ([("a", (0, 0))], "expected a Query or \\(id, start, goal\\)"),
    ([(None, (0, 0), (1, 1))], "query 0, column id"),
    ([], "none given"),
])
def test_query_list_errors(queries, match):
    with pytest.raises(InvalidInputError, match=match):
        QueryList(queries)


def test_as_query_table_refuses_the_other_kind(tmp_path):
    table = QueryList([("a", (0, 0), (1, 1))])
    assert as_query_table(table) is table
    with pytest.raises(InvalidInputError, match="do not fit"):
        as_query_table(table, geo=True)


def test_parquet_queries_when_pyarrow_works(tmp_path):
    pa, pq = pyarrow_or_skip()
    path = tmp_path / "q.parquet"
    pq.write_table(pa.table({"id": ["a", "b"], "start_x": [0.0, 1.0], "start_y": [0.0, 1.0],
                             "goal_x": [2.0, 3.0], "goal_y": [2.0, 3.5]}), path)
    table = QueryFile(path)
    assert table.count == 2
    assert [q.goal for c in table.chunks(5) for q in c.queries()] == [(2.0, 2.0), (3.0, 3.5)]
    pq.write_table(pa.table({"id": ["a"], "start_x": [0.0], "start_y": [None],
                             "goal_x": [2.0], "goal_y": [2.0]}), path)
    with pytest.raises(InvalidInputError, match="row 1, column start_y"):
        QueryFile(path)


def test_tables_know_the_box_of_their_end_points(tmp_path):
    path = tmp_path / "q.csv"
    path.write_text("id,start_lon,start_lat,goal_lon,goal_lat,start_z,goal_z\n"
                    "a,1,2,3,4,10,20\nb,-5,6,0.5,-7,0,0\n")
    assert QueryFile(path, geo=True).bounds == (-5.0, -7.0, 3.0, 6.0)
    listed = QueryList([("a", (1, 2), (3, 4)), ("b", (-5, 6), (0.5, -7))])
    assert listed.bounds == (-5.0, -7.0, 3.0, 6.0)
