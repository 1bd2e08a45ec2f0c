"""Recipes: what a worker builds once and plans many queries with."""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import igpath.io.geoenv as geoenv
from igpath.batch.queries import QueryChunk, QueryList
from igpath.batch.recipe import plan_chunk
from igpath.batch.runner import make_recipe
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import read_geojson

from .helpers import direct_row, random_queries

EXAMPLE = Path(__file__).parents[2] / "examples" / "heathrow-illustrative.geojson"
QUERIES = [("a", (-0.5060, 51.4720), (-0.4180, 51.4715)),
           ("b", (-0.4180, 51.4715), (-0.5060, 51.4720)),
           ("c", (-0.5100, 51.4800), (-0.4300, 51.4650)),
           ("inside", (-0.4880, 51.4726), (-0.4180, 51.4715)),  # in Terminal 5: invalid
           ("d", (-0.5060, 51.4720), (-0.5050, 51.4725))]


def _chunk(queries):
    return QueryChunk([q for q, _, _ in queries],
                      np.array([[*s, *g] for _, s, g in queries], dtype=np.float64))


def _corners(bounds):
    w, s, e, n = bounds
    return [(w, s), (w, n), (e, s), (e, n)]


@pytest.mark.parametrize("method, model", [("polyanya", None), ("igp", "hull")])
def test_a_geographic_recipe_prepares_the_zones_once(monkeypatch, method, model):
    scenario = read_geojson(EXAMPLE)
    table = QueryList(QUERIES, geo=True)
    recipe = replace(make_recipe(scenario, method, model=model, clearance=30.0),
                     extent=table.bounds)
    built = []
    real = geoenv.build_zone_model
    monkeypatch.setattr(geoenv, "build_zone_model",
                        lambda *a, **k: built.append(a[0]) or real(*a, **k))
    rows = recipe.build().plan_chunk(_chunk(QUERIES))
    # The hull model (always built) and the model flown, once for all five queries.
    assert len(built) == len(set(built)) <= 2
    statuses = {r.id: r.status for r in rows}
    assert statuses.pop("inside") == "invalid"
    assert set(statuses.values()) == {"success"}
    for row, (qid, s, g) in zip(rows, QUERIES, strict=True):
        if qid == "inside":
            assert "lies inside no-fly zone" in row.message
            continue
        direct = GeoEnvironment(scenario, 30.0, start=s, goal=g,
                                extent=_corners(table.bounds)).plan(method, model=model)
        assert row.length == direct.result.length
        np.testing.assert_array_equal(row.path, direct.lonlat)


def test_queries_too_far_apart_for_one_projection_get_one_each():
    scenario = read_geojson(EXAMPLE)
    far = QUERIES[:2] + [("far", (-0.5060, 51.4720), (8.0, 51.4715))]
    table = QueryList(far, geo=True)
    recipe = replace(make_recipe(scenario, clearance=30.0), extent=table.bounds)
    assert recipe.corners() is None  # 600 km across: no single local projection holds it
    rows = recipe.build().plan_chunk(_chunk(far))
    for row, (_, s, g) in zip(rows[:2], far[:2], strict=True):
        direct = GeoEnvironment(scenario, 30.0, start=s, goal=g).plan()
        assert row.status == "success" and row.length == direct.result.length
    assert rows[2].status == "invalid" and "local projection holds at most" in rows[2].message


def test_a_recipe_without_an_extent_projects_query_by_query():
    scenario = read_geojson(EXAMPLE)
    recipe = make_recipe(scenario, clearance=30.0)
    assert recipe.extent is None and recipe.corners() is None
    row = recipe.build().plan_chunk(_chunk(QUERIES[:1]))[0]
    direct = GeoEnvironment(scenario, 30.0, start=QUERIES[0][1], goal=QUERIES[0][2]).plan()
    assert row.length == direct.result.length


@pytest.mark.parametrize("method", ["polyanya", "visgraph", "igp"])
def test_threads_of_one_worker_share_a_prepared_recipe_safely(dense_env, method):
    # A Dask worker with several threads runs chunks concurrently on one prepared recipe.
    recipe = make_recipe(dense_env, method)
    chunks = [_chunk(random_queries(12, seed=k)) for k in range(8)]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda c: plan_chunk(recipe, c)[2], chunks))
    for chunk, rows in zip(chunks, results, strict=True):
        for row, query in zip(rows, chunk.queries(), strict=True):
            status, length, path, _ = direct_row(dense_env, query.start, query.goal, method)
            assert row.status == status and (row.length == length or status != "success")
            if status == "success":
                np.testing.assert_array_equal(row.path, path)
