"""plan_many and plan_to_file: rows equal direct env.plan calls, failures are rows."""

import numpy as np
import pytest
import shapely

import igpath
from igpath.batch import plan_many, plan_to_file, read_results
from igpath.batch.prepared import Prepared
from igpath.batch.runner import BatchSummary, make_backend, make_recipe

from .helpers import direct_row, random_queries, write_queries_csv


def _check_equal_to_direct(env, rows, queries, method="igp", **kwargs):
    by_id = {r.id: r for r in rows}
    assert len(by_id) == len(rows) == len(queries)  # every id exactly once
    for qid, start, goal in queries:
        status, length, path, message = direct_row(env, start, goal, method, **kwargs)
        row = by_id[qid]
        assert row.status == status, qid
        assert row.length == length, qid  # bit for bit, not approximately
        assert row.message == " ".join(message.split())
        np.testing.assert_array_equal(row.path if status == "success" else path[:0],
                                      path if status == "success" else path[:0])


@pytest.mark.parametrize("method", ["igp", "traditional"])
def test_rows_equal_direct_plan_calls_bit_for_bit(dense_env, method):
    queries = random_queries(240, seed=3)
    rows = list(plan_many(dense_env, queries, method, workers=2))
    _check_equal_to_direct(dense_env, rows, queries, method)
    statuses = {r.status for r in rows}
    assert {"success", "invalid"} <= statuses  # random points land inside obstacles too
    if method == "traditional":
        assert "failed" in statuses


def test_options_reach_the_workers(dense_env):
    queries = random_queries(40, seed=4)
    rows = list(plan_many(dense_env, queries, "astar", workers=2, resolution=0.5))
    _check_equal_to_direct(dense_env, rows, queries, "astar", resolution=0.5)


def test_no_path_in_the_polygon_model_is_a_row():
    ring = shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)],
                           [[(3, 3), (7, 3), (7, 7), (3, 7)]])
    env = igpath.Environment([ring], clearance=0.2)
    queries = [("in", (-2, -2), (5, 5)), ("out", (-2, -2), (12, 12))]
    rows = {r.id: r for r in plan_many(env, queries, "visgraph", model="polygon", workers=1)}
    assert rows["in"].status == "no_path" and rows["in"].message
    assert rows["out"].status == "success"
    _check_equal_to_direct(env, list(rows.values()), queries, "visgraph", model="polygon")


def test_timeout_is_a_row(dense_env):
    queries = random_queries(30, seed=5)
    rows = list(plan_many(dense_env, queries, "astar", workers=2, resolution=0.25,
                          time_limit=1e-6))
    assert len(rows) == 30
    timed_out = [r for r in rows if r.status == "timeout"]
    assert timed_out and all(r.message and r.waypoints == 0 for r in timed_out)


def test_a_planner_that_raises_is_an_error_row(dense_env, monkeypatch):
    prepared = Prepared.build(make_recipe(dense_env))

    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(prepared.env, "plan", broken)
    row = prepared.plan("x", np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    assert row.status == "error" and row.message == "ZeroDivisionError: a bug"


@pytest.mark.parametrize("kwargs, match", [
    ({"method": "nope"}, "method"),
    ({"resolution": -1.0, "method": "astar"}, "resolution"),
    ({"shortcut": True, "method": "astar"}, "unknown option 'shortcut'"),
    ({"time_limit": 0}, "time_limit"),
    ({"model": "polygon"}, "obstacles|model"),
    ({"workers": 0}, "workers"),
    ({"clearance": 1.0}, "clearance"),
])
def test_bad_settings_raise_before_planning(dense_env, kwargs, match):
    with pytest.raises(igpath.InvalidInputError, match=match):
        list(plan_many(dense_env, random_queries(3), **kwargs))


def test_plan_many_refuses_a_non_environment():
    with pytest.raises(igpath.InvalidInputError, match="expected an igpath.Environment"):
        plan_many([[(0, 0), (1, 0), (1, 1)]], random_queries(2))


def test_plan_to_file_then_resume_gives_every_id_once(dense_env, tmp_path):
    queries = random_queries(120, seed=6)
    qfile = write_queries_csv(tmp_path / "q.csv", queries)
    out = tmp_path / "r.csv"
    first = plan_to_file(dense_env, write_queries_csv(tmp_path / "half.csv", queries[:50]),
                         out, workers=2)
    assert isinstance(first, BatchSummary) and first.written == 50 and first.skipped == 0
    again = plan_to_file(dense_env, qfile, out, workers=2, resume=True)
    assert again.skipped == 50 and again.written == 70
    assert sum(again.earlier.values()) == 50
    rows = read_results(out)
    _check_equal_to_direct(dense_env, rows, queries)
    nothing = plan_to_file(dense_env, qfile, out, workers=1, resume=True)
    assert nothing.written == 0 and nothing.skipped == 120
    assert len(read_results(out)) == 120


def test_make_backend_defaults_to_the_local_pool():
    backend = make_backend()
    assert backend.name == "local" and backend.workers >= 1


def test_altitudes_on_a_2d_environment_plan_at_one_cruise_level():
    # A 2-D environment's obstacles are prisms of unlimited height: a 3-D query is flown
    # around them at one altitude, exactly as env.plan flies it.
    env = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0)
    queries = [("a", (0, 0, 5), (6, 0, 5))]
    rows = list(plan_many(env, queries, workers=1))
    direct = env.plan((0, 0, 5), (6, 0, 5))
    assert rows[0].status == "success" == direct.status.value
    assert rows[0].length == direct.length and rows[0].cost == direct.cost
    np.testing.assert_array_equal(rows[0].path, direct.path)
    assert np.all(rows[0].path[:, 2] == 5.0)


def _space():
    wall = igpath.Prism([(8, -20), (12, -20), (12, 20), (8, 20)], bottom=0, top=10)
    zone = igpath.Prism([(14, -3), (16, -3), (16, 3), (14, 3)], bottom=20, top=40)
    return igpath.Environment3D([wall, zone], band=(0, 60), clearance=0.5)


def _space_queries(n, seed):
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(-5, 25, (n, 2)), rng.uniform(0, 50, n),
                           rng.uniform(-5, 25, (n, 2)), rng.uniform(0, 50, n)])
    return [(f"s{i}", tuple(p[:3]), tuple(p[3:])) for i, p in enumerate(pts.tolist())]


@pytest.mark.parametrize("method, costs", [("layered", {}), ("igp", {"climb_cost": 3.0}),
                                           ("visgraph", {"model": "polygon"})])
def test_3d_rows_equal_direct_environment3d_plans(method, costs):
    env = _space()
    queries = _space_queries(60, seed=5)
    rows = {r.id: r for r in plan_many(env, queries, method, workers=2, **costs)}
    assert len(rows) == len(queries)
    statuses = set()
    for qid, start, goal in queries:
        try:
            direct = env.plan(start, goal, method, **costs)
        except igpath.InvalidInputError as exc:
            assert rows[qid].status == "invalid" and rows[qid].message == str(exc)
            statuses.add("invalid")
            continue
        row = rows[qid]
        assert row.status == direct.status.value, qid
        assert (row.length, row.cost) == (direct.length, direct.cost), qid  # bit for bit
        np.testing.assert_array_equal(row.path, direct.path)
        statuses.add(row.status)
    assert {"success", "invalid"} <= statuses  # some random ends fall inside the wall


def test_3d_batch_refuses_2d_queries_and_bad_settings_before_planning():
    env = _space()
    with pytest.raises(igpath.InvalidInputError, match="needs start_z and goal_z"):
        list(plan_many(env, [("a", (0, 0), (20, 0))], workers=1))
    with pytest.raises(igpath.InvalidInputError, match="method"):
        make_recipe(env, "nope")
    with pytest.raises(igpath.InvalidInputError, match="climb_cost"):
        make_recipe(env, "layered", climb_cost=-1)
    with pytest.raises(igpath.InvalidInputError, match="clearance"):
        make_recipe(env, "layered", clearance=2.0)
    with pytest.raises(igpath.InvalidInputError, match="supports only"):
        make_recipe(env, "igp", model="polygon")


def test_a_batch_that_cannot_start_leaves_an_existing_file_untouched(dense_env, tmp_path,
                                                                      monkeypatch):
    from igpath.batch import runner
    from igpath.batch.dask_backend import DaskBackend

    # A scheduler nobody answers at (a short timeout: the real default is 30 s).
    monkeypatch.setattr(runner, "make_backend",
                        lambda workers, scheduler: DaskBackend(scheduler, timeout=1))
    out = tmp_path / "r.csv"
    out.write_text("precious\n")
    with pytest.raises(igpath.InvalidInputError, match="cannot connect"):
        plan_to_file(dense_env, random_queries(5), out, scheduler="tcp://127.0.0.1:9")
    assert out.read_text() == "precious\n"


def test_default_method_is_what_igpath_plan_flies():
    from pathlib import Path

    from igpath.io.geoenv import GeoEnvironment
    from igpath.io.geojson import read_geojson

    zones = read_geojson(Path(__file__).parents[2] / "examples" / "heathrow-illustrative.geojson")
    assert make_recipe(zones).settings.method == "polyanya"  # the zones' exact shapes
    plane = igpath.Environment([[(2, -1), (4, -1), (4, 1), (2, 1)]], clearance=0.0)
    assert make_recipe(plane).settings.method == "igp"
    start, goal = (-0.5060, 51.4720), (-0.4180, 51.4715)
    row = next(iter(plan_many(zones, [("a", start, goal)], workers=1, clearance=30.0)))
    direct = GeoEnvironment(zones, 30.0, start=start, goal=goal).plan()
    assert row.status == "success" and row.length == direct.result.length
    np.testing.assert_array_equal(row.path, direct.lonlat)
