"""Geographic recipes: zones prepared once per worker, rows equal to single plans."""

from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest

import igpath.io.geoenv as geoenv
from igpath import InvalidInputError
from igpath.airspace import read_zones
from igpath.airspace.planning import AirspaceEnvironment
from igpath.batch import plan_many
from igpath.batch.prepared import Prepared
from igpath.batch.queries import QueryChunk, QueryList
from igpath.batch.runner import make_recipe
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import read_geojson
from igpath.threed.geo import GeoEnvironment3D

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
    rows = Prepared.build(recipe).plan_chunk(_chunk(QUERIES))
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
    rows = Prepared.build(recipe).plan_chunk(_chunk(far))
    for row, (_, s, g) in zip(rows[:2], far[:2], strict=True):
        direct = GeoEnvironment(scenario, 30.0, start=s, goal=g).plan()
        assert row.status == "success" and row.length == direct.result.length
    assert rows[2].status == "invalid" and "local projection holds at most" in rows[2].message


def test_a_recipe_without_an_extent_projects_query_by_query():
    scenario = read_geojson(EXAMPLE)
    recipe = make_recipe(scenario, clearance=30.0)
    assert recipe.extent is None and recipe.corners() is None
    row = Prepared.build(recipe).plan_chunk(_chunk(QUERIES[:1]))[0]
    direct = GeoEnvironment(scenario, 30.0, start=QUERIES[0][1], goal=QUERIES[0][2]).plan()
    assert row.length == direct.result.length


# -- queries with altitudes: 3-D among the zones' prisms, geozone files decided once -------------
ED269 = Path(__file__).parents[2] / "examples" / "ed269-example.json"
AT = datetime(2026, 6, 20, 12, 0, tzinfo=UTC)
QUERIES_3D = [("a", (-0.505, 51.470, 60.0), (-0.430, 51.4745, 60.0)),
              ("b", (-0.430, 51.4745, 30.0), (-0.505, 51.470, 90.0)),
              ("prison", (-0.485, 51.472, 60.0), (-0.430, 51.4745, 60.0)),
              ("c", (-0.500, 51.480, 40.0), (-0.440, 51.462, 80.0))]


def _rows_by_id(env, queries, **kwargs):
    return {r.id: r for r in plan_many(env, queries, workers=1, **kwargs)}


def test_a_geozone_batch_equals_airspace_plans_in_its_projection():
    zones = read_zones(ED269)
    rows = _rows_by_id(zones, QUERIES_3D, clearance=30.0, at=AT)
    table = QueryList(QUERIES_3D, geo=True)
    band = (0.0, 90.0)  # from the ground to the highest end point
    for qid, s, g in QUERIES_3D:
        try:
            direct = AirspaceEnvironment(zones.zones, 30.0, start=s[:2], goal=g[:2], at=AT,
                                         start_altitude=s[2], goal_altitude=g[2], band=band,
                                         extent=_corners(table.bounds)).plan("layered")
        except InvalidInputError as exc:
            assert rows[qid].status == "invalid" and rows[qid].message == str(exc)
            continue
        assert rows[qid].status == "success" and rows[qid].cost == direct.result.cost
        np.testing.assert_array_equal(rows[qid].path,
                                      np.column_stack([direct.lonlat, direct.altitudes_m]))
    assert rows["prison"].status == "invalid" and "EXA0001" in rows["prison"].message
    assert sum(r.status == "success" for r in rows.values()) == 3


def test_a_3d_geojson_batch_equals_geoenvironment3d_plans():
    scenario = read_geojson(EXAMPLE)
    queries = [q for q in QUERIES_3D if q[0] != "prison"]
    rows = _rows_by_id(scenario, queries, clearance=30.0, band=(0.0, 150.0), climb_cost=2.0)
    table = QueryList(queries, geo=True)
    for qid, s, g in queries:
        direct = GeoEnvironment3D(scenario, 30.0, start=s[:2], goal=g[:2], start_altitude=s[2],
                                  goal_altitude=g[2], band=(0.0, 150.0),
                                  extent=_corners(table.bounds)).plan(climb_cost=2.0)
        assert rows[qid].status == "success" and rows[qid].cost == direct.result.cost
        np.testing.assert_array_equal(rows[qid].path,
                                      np.column_stack([direct.lonlat, direct.altitudes_m]))


@pytest.mark.parametrize("zones, queries, kwargs, message", [
    ("ed269", QUERIES[:1], {}, r"a geozone file \(ED-269 / ED-318\) is planned in 3-D"),
    ("geojson", QUERIES[:1], {"band": (0.0, 100.0)}, r"only for queries with altitudes"),
    ("geojson", QUERIES[:1], {"climb_cost": 2.0}, r"only for queries with altitudes"),
    ("geojson", QUERIES[:1], {"method": "layered"}, r"only for queries with altitudes"),
    ("geojson", QUERIES_3D[:1], {"at": AT}, r"at, authorised, home altitude: only for geozone"),
    ("geojson", QUERIES_3D[:1], {"climb_cost": -1.0}, r"climb_cost: must be >= 0"),
    ("ed269", QUERIES_3D[:1], {"method": "igp", "model": "polygon"},
     r"model: method 'igp' supports only 'hull'"),
    ("geojson", QUERIES_3D[:1], {"clearance": -2.0}, r"clearance: must be a finite number"),
])
def test_geographic_settings_are_refused_before_planning(zones, queries, kwargs, message):
    env = read_zones(ED269) if zones == "ed269" else read_geojson(EXAMPLE)
    with pytest.raises(InvalidInputError, match=message):
        list(plan_many(env, queries, workers=1, **kwargs))
